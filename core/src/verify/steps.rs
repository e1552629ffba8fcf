//! Each step's scene against its pose and the analysis settings, its fingers against the object,
//! and its modes, forces and stability re-checked by the mode engine.

use nalgebra::Vector3;

use super::Problems;
use super::compare::*;
use crate::geometry::RigidObject;
use crate::modes::{Analyzer, Criterion, Evaluation, meets_stability};
use crate::plan::{MotionParams, Plan, PlanStatus, Step};
use crate::states::FingerPlacement;

/// Per step: the scene against the pose, fingers, modes, forces and stability. Returns the mode
/// switches, the relocations and the smallest stability (`None` if a step has none).
pub(super) fn check_steps(
    plan: &Plan,
    object: &RigidObject,
    p: &mut Problems,
) -> (usize, usize, Option<f64>) {
    let a = &plan.analysis;
    let o = &plan.object;
    let mut previous: Option<&Step> = None;
    let (mut switches, mut relocations) = (0, 0);
    let mut min_z = Some(f64::INFINITY);
    for (i, s) in plan.steps.iter().enumerate() {
        let x = pose(s);
        let up = x.rotation.inverse() * Vector3::z();
        let n_f = s.fingers.len();
        // The scene against the pose and the analysis settings.
        let sc = &s.scene;
        if s.support.vertices.len() != sc.environment.len() {
            p.step(
                i,
                "scene.environment does not have one contact per support vertex",
            );
        }
        for (k, (&v, e)) in s.support.vertices.iter().zip(&sc.environment).enumerate() {
            let Some(vertex) = o.vertices.get(v) else {
                p.step(i, format!("support vertex {v} does not exist"));
                continue;
            };
            if !close3(&e.point, &Vector3::from(*vertex)) {
                p.step(
                    i,
                    format!("scene.environment[{k}].point is not at object vertex {v}"),
                );
            }
            if !close_v(&Vector3::from(e.normal).normalize(), &up) {
                p.step(
                    i,
                    format!("scene.environment[{k}].normal is not the table normal"),
                );
            }
            if !close(e.friction, a.table_friction) {
                p.step(
                    i,
                    format!("scene.environment[{k}].friction differs from analysis.table_friction"),
                );
            }
            let z = (x * nalgebra::Point3::from(Vector3::from(*vertex))).z;
            if z.abs() > GEOMETRY_TOLERANCE {
                p.step(
                    i,
                    format!("support vertex {v} is at height {z:.3e} m, not on the table"),
                );
            }
        }
        if !close3(
            &sc.gravity,
            &(x.rotation.inverse() * Vector3::new(0.0, 0.0, -a.gravity)),
        ) {
            p.step(
                i,
                "scene.gravity is not analysis.gravity pointing down in the world",
            );
        }
        if sc.cone_edges != a.cone_edges {
            p.step(i, "scene.cone_edges differs from analysis.cone_edges");
        }
        let inertia_scale = o
            .inertia
            .iter()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        if !close_at(sc.object.mass, o.mass, 0.0) {
            p.step(i, "scene.object.mass differs from the object's");
        }
        if sc
            .object
            .inertia
            .iter()
            .flatten()
            .zip(o.inertia.iter().flatten())
            .any(|(a, b)| !close_at(*a, *b, inertia_scale))
        {
            p.step(i, "scene.object.inertia differs from the object's");
        }
        if sc
            .external_wrench
            .is_some_and(|w| w.iter().any(|v| *v != 0.0))
        {
            p.step(
                i,
                "scene.external_wrench: a plan's scenes carry no external wrench",
            );
        }
        if o.vertices
            .iter()
            .any(|v| (x * nalgebra::Point3::from(Vector3::from(*v))).z < -GEOMETRY_TOLERANCE)
        {
            p.step(i, "an object vertex is below the table");
        }
        // Fingers.
        if sc.fingers.len() != n_f {
            p.step(
                i,
                format!(
                    "scene.fingers has {} entries for {n_f} fingers",
                    sc.fingers.len()
                ),
            );
        }
        let size = object.radius().max(1e-9);
        let placements: Vec<FingerPlacement> = s
            .fingers
            .iter()
            .enumerate()
            .map(|(k, f)| {
                let (fp, d) = FingerPlacement::snapped(object, &Vector3::from(f.point));
                if d > GEOMETRY_TOLERANCE * size {
                    p.step(
                        i,
                        format!("fingers[{k}].point is {d:.3e} m off the object's surface"),
                    );
                } else if !object.has_material(fp.face, &fp.point) {
                    p.step(
                        i,
                        format!(
                            "fingers[{k}].point is on the convex hull but not on the object's surface"
                        ),
                    );
                } else if !close3(&f.normal, &fp.normal) {
                    p.step(
                        i,
                        format!(
                            "fingers[{k}].normal is not the inward normal of face {}",
                            fp.face
                        ),
                    );
                }
                fp
            })
            .collect();
        for (k, f) in s.fingers.iter().enumerate() {
            if let Some(sf) = sc.fingers.get(k) {
                if !close3(&f.point, &Vector3::from(sf.point))
                    || !close3(&f.normal, &Vector3::from(sf.normal))
                {
                    p.step(i, format!("fingers[{k}] differs from scene.fingers[{k}]"));
                }
                if !close_at(sf.max_normal_force, a.max_normal_force, 0.0)
                    || !close(sf.friction, a.finger_friction)
                {
                    p.step(i, format!("scene.fingers[{k}] limit or friction differs from the analysis settings"));
                }
            }
            let world = x * nalgebra::Point3::from(Vector3::from(f.point));
            if !close3(&f.world, &world.coords) {
                p.step(
                    i,
                    format!("fingers[{k}].world is not the object point in the world"),
                );
            }
            if world.z <= 0.0 {
                p.step(i, format!("fingers[{k}] is at or below the table"));
            }
            let moved = previous.is_some_and(|q| {
                q.fingers
                    .get(k)
                    .is_none_or(|g| !close3(&g.point, &Vector3::from(f.point)))
            });
            let relocating =
                s.motion.instant == 0 && matches!(s.motion.params, MotionParams::Relocate { .. });
            if moved && !relocating {
                p.step(
                    i,
                    format!("fingers[{k}] moved on the object without a relocation"),
                );
            }
        }
        if let Some(q) = previous
            && q.fingers.len() != n_f
        {
            p.step(
                i,
                format!("{n_f} fingers, the previous step has {}", q.fingers.len()),
            );
        }
        if s.support.kind == crate::states::SupportKind::Face {
            for (k, f) in placements.iter().enumerate() {
                if object.hull.faces[f.face]
                    .support
                    .iter()
                    .all(|v| s.support.vertices.contains(v))
                {
                    p.step(
                        i,
                        format!("fingers[{k}] sits on the face touching the table"),
                    );
                }
            }
        }
        // Modes, forces, stability.
        let z = check_modes(i, s, plan, p);
        match (z, min_z) {
            (Some(z), Some(m)) => min_z = Some(m.min(z)),
            _ => min_z = None,
        }
        let sw = match (previous.and_then(|q| q.modes.as_ref()), &s.modes) {
            (Some(a), Some(b)) if a.len() == b.len() => {
                a.iter().zip(b).filter(|(x, y)| x != y).count()
            }
            _ => 0,
        };
        if sw != s.mode_switches {
            p.step(
                i,
                format!(
                    "mode_switches is {}, the modes differ in {sw} finger{}",
                    s.mode_switches,
                    if sw == 1 { "" } else { "s" }
                ),
            );
        }
        switches += sw;
        relocations += usize::from(
            s.motion.instant == 0 && matches!(s.motion.params, MotionParams::Relocate { .. }),
        );
        previous = Some(s);
    }
    (switches, relocations, min_z.filter(|z| z.is_finite()))
}

/// The step's modes and forces re-checked by the mode engine; returns its stability.
fn check_modes(i: usize, s: &Step, plan: &Plan, p: &mut Problems) -> Option<f64> {
    let n_f = s.fingers.len();
    let (Some(modes), Some(forces), Some(z)) = (&s.modes, &s.commanded_normal_forces, s.stability)
    else {
        if plan.status == PlanStatus::Found {
            p.step(i, "has no modes, but the plan's status is found");
        }
        return None;
    };
    // One entry per finger and a force exactly for each force finger: `check_structure`.
    let mut ok = true;
    let limit = plan.analysis.max_normal_force;
    for (k, f) in forces.iter().enumerate() {
        if let Some(f) = f.filter(|f| *f > limit * (1.0 + VALUE_TOLERANCE)) {
            p.step(
                i,
                format!("commanded force {f} N of finger {k} is outside [0, max_normal_force = {limit} N]"),
            );
            ok = false;
        }
    }
    if plan.status == PlanStatus::Found && !meets_stability(z, plan.analysis.min_stability) {
        p.step(
            i,
            format!(
                "stability {z} is below min_stability {}",
                plan.analysis.min_stability
            ),
        );
    }
    if s.scene.fingers.len() != n_f {
        ok = false;
    }
    if !ok {
        return Some(z);
    }
    let scene = match s.scene.to_scene() {
        Ok(sc) => sc,
        Err(e) => {
            p.step(i, format!("scene is invalid: {e}"));
            return Some(z);
        }
    };
    // Stabilities agree to a relative 1e-6, or to 1e-9 of the scene's force scale (the reports'
    // rounding is ten digits below it): the same verdict in any units.
    let scale = scene.force_scale();
    let a = Analyzer::new(scene);
    match a.evaluate(modes, Criterion::MaxStability) {
        Ok(Evaluation::Stable { .. }) => {}
        Ok(Evaluation::ExcessiveInternalForce) => {
            p.step(i, "modes allow excessive internal force");
        }
        Ok(Evaluation::Infeasible) => p.step(i, "modes admit no equilibrium"),
        Err(e) => p.step(i, e),
    }
    match a.stability_with_forces(modes, forces) {
        Ok(Some(zf))
            if (zf - z).abs() <= VALUE_TOLERANCE * zf.abs().max(z.abs()) + 1e-9 * scale => {}
        Ok(Some(zf)) => p.step(
            i,
            format!("stability is {z}, the commanded forces certify {zf}"),
        ),
        Ok(None) => p.step(i, "the commanded forces admit no equilibrium"),
        Err(e) => p.step(i, e),
    }
    Some(z)
}
