//! `graspless verify`: re-derive and re-check every step of a plan file.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use crate::modes::{Analyzer, Criterion, Evaluation};
use crate::plan::{PLAN_FORMAT, Plan, PlanStatus, Step};
use crate::states::Primitive;

/// Geometric tolerance (m, and for unit vectors).
const GEOMETRY_TOLERANCE: f64 = 1e-6;
/// Tolerance on re-computed stabilities and forces (absolute, plus relative to their size).
const VALUE_TOLERANCE: f64 = 1e-5;

fn close3(a: &[f64; 3], b: &Vector3<f64>) -> bool {
    (Vector3::from(*a) - b).norm() <= GEOMETRY_TOLERANCE * (1.0 + b.norm())
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= VALUE_TOLERANCE * (1.0 + a.abs().max(b.abs()))
}

fn rotation(step: &Step) -> UnitQuaternion<f64> {
    let [w, x, y, z] = step.pose.quaternion;
    UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
}

fn world(step: &Step, p: &[f64; 3]) -> Vector3<f64> {
    rotation(step) * Vector3::from(*p) + Vector3::from(step.pose.position)
}

/// Every problem found in `plan` (empty when it verifies).
pub fn verify_plan(plan: &Plan) -> Vec<String> {
    let mut problems = Vec::new();
    let mut bad = |i: Option<usize>, msg: String| {
        problems.push(match i {
            Some(i) => format!("step {i}: {msg}"),
            None => msg,
        })
    };
    if plan.format != PLAN_FORMAT {
        bad(
            None,
            format!("format is `{}`, expected `{PLAN_FORMAT}`", plan.format),
        );
    }
    let o = &plan.object;
    let n_vertices = o.vertices.len();
    let mut gravity: Option<f64> = None;
    let mut previous: Option<&Step> = None;
    let (mut switches, mut relocations) = (0, 0);
    let mut min_stability = f64::INFINITY;
    for (i, s) in plan.steps.iter().enumerate() {
        let at = Some(i);
        if s.index != i {
            bad(at, format!("index is {}", s.index));
        }
        if s.support.vertices.iter().any(|&v| v >= n_vertices)
            || s.support.vertices.len() != s.scene.environment.len()
        {
            bad(
                at,
                "support does not match the scene's environment contacts".into(),
            );
            continue;
        }
        let r = rotation(s);
        let up = r.inverse() * Vector3::z();
        // Scene re-derived from the object and the pose.
        for (k, (&v, e)) in s
            .support
            .vertices
            .iter()
            .zip(&s.scene.environment)
            .enumerate()
        {
            if !close3(&e.point, &Vector3::from(o.vertices[v])) {
                bad(at, format!("environment[{k}] is not at object vertex {v}"));
            }
            if !close3(&e.normal, &up) {
                bad(
                    at,
                    format!("environment[{k}] normal is not the table normal in the object frame"),
                );
            }
            let z = world(s, &o.vertices[v]).z;
            if z.abs() > GEOMETRY_TOLERANCE {
                bad(
                    at,
                    format!("support vertex {v} is at height {z:.3e}, not on the table"),
                );
            }
        }
        let g = Vector3::from(s.scene.gravity);
        let gn = g.norm();
        if !close3(
            &s.scene.gravity,
            &(r.inverse() * Vector3::new(0.0, 0.0, -gn)),
        ) {
            bad(at, "gravity is not vertical in the world".into());
        }
        match gravity {
            Some(g0) if !close(g0, gn) => bad(at, format!("gravity {gn} differs from {g0}")),
            _ => gravity = Some(gn),
        }
        if !close(s.scene.object.mass, o.mass) {
            bad(at, "scene mass differs from the object's".into());
        }
        for v in &o.vertices {
            let z = world(s, v).z;
            if z < -GEOMETRY_TOLERANCE {
                bad(at, format!("object vertex below the table (z = {z:.3e})"));
                break;
            }
        }
        if s.fingers.len() != s.scene.fingers.len() {
            bad(at, "fingers do not match the scene".into());
        }
        for (k, (f, sf)) in s.fingers.iter().zip(&s.scene.fingers).enumerate() {
            if !close3(&f.point, &Vector3::from(sf.point))
                || !close3(&f.normal, &Vector3::from(sf.normal))
            {
                bad(at, format!("finger {k} differs from the scene"));
            }
            if world(s, &f.point).z <= 0.0 {
                bad(at, format!("finger {k} is at or below the table"));
            }
            if let Some(p) = previous
                && p.fingers.len() == s.fingers.len()
                && s.primitive != Primitive::Relocate
                && (!close3(&p.fingers[k].point, &Vector3::from(f.point)))
            {
                bad(
                    at,
                    format!("finger {k} moved on the object without a relocation"),
                );
            }
        }
        // Kinematic consistency with the previous step.
        if let Some(p) = previous {
            for (k, &v) in p.support.vertices.iter().enumerate() {
                let vel = p.scene.environment[k]
                    .velocity
                    .map_or(Vector3::zeros(), |v| rotation(p) * Vector3::from(v));
                let (a, b) = (world(p, &o.vertices[v]), world(s, &o.vertices[v]));
                let moved = b - a;
                if vel.norm() == 0.0 {
                    if s.support.vertices.contains(&v) && moved.norm() > GEOMETRY_TOLERANCE {
                        bad(
                            at,
                            format!("sticking contact {v} moved by {:.3e} m", moved.norm()),
                        );
                    }
                } else if p.primitive == Primitive::Slide {
                    let along = moved.dot(&vel.normalize());
                    if (moved - vel.normalize() * along).norm() > GEOMETRY_TOLERANCE
                        || along < -GEOMETRY_TOLERANCE
                    {
                        bad(
                            at,
                            format!("sliding contact {v} did not move along its velocity"),
                        );
                    }
                }
            }
        }
        // Modes re-checked with the mode engine on the embedded scene.
        match (&s.modes, &s.commanded_normal_forces, s.stability) {
            (Some(modes), Some(forces), Some(z)) => match s.scene.to_scene() {
                Err(e) => bad(at, format!("embedded scene is invalid: {e}")),
                Ok(scene) => {
                    let a = Analyzer::new(scene);
                    match a.evaluate(modes, Criterion::MaxStability) {
                        Ok(Evaluation::Stable { .. }) => match a
                            .stability_with_forces(modes, forces)
                        {
                            Ok(Some(zf)) if close(zf, z) => {}
                            Ok(Some(zf)) => bad(at, format!("stability {z} recomputes as {zf}")),
                            Ok(None) => bad(at, "the commanded forces admit no equilibrium".into()),
                            Err(e) => bad(at, e.to_string()),
                        },
                        Ok(other) => {
                            bad(at, format!("modes {modes:?} are not admissible: {other:?}"))
                        }
                        Err(e) => bad(at, e.to_string()),
                    }
                    if z <= 0.0 {
                        bad(at, "stability is not positive".into());
                    }
                    min_stability = min_stability.min(z);
                }
            },
            _ => {
                if plan.status == PlanStatus::Found {
                    bad(at, "no modes, but the plan says found".into());
                }
                min_stability = f64::NEG_INFINITY;
            }
        }
        let sw = match (previous.and_then(|p| p.modes.as_ref()), &s.modes) {
            (Some(a), Some(b)) if a.len() == b.len() => {
                a.iter().zip(b).filter(|(x, y)| x != y).count()
            }
            _ => 0,
        };
        if sw != s.mode_switches {
            bad(
                at,
                format!(
                    "mode_switches is {}, the modes differ in {sw} fingers",
                    s.mode_switches
                ),
            );
        }
        switches += sw;
        relocations += usize::from(s.primitive == Primitive::Relocate);
        previous = Some(s);
    }
    if plan.status == PlanStatus::Found
        && plan
            .steps
            .last()
            .is_none_or(|s| s.primitive != Primitive::Rest)
    {
        bad(None, "the last step is not a rest step".into());
    }
    let m = &plan.summary;
    if m.steps != plan.steps.len() {
        bad(
            None,
            format!(
                "summary.steps is {}, the plan has {}",
                m.steps,
                plan.steps.len()
            ),
        );
    }
    if m.mode_switches != switches {
        bad(
            None,
            format!(
                "summary.mode_switches is {}, the steps add up to {switches}",
                m.mode_switches
            ),
        );
    }
    if m.relocations != relocations {
        bad(
            None,
            format!(
                "summary.relocations is {}, the plan has {relocations} relocate steps",
                m.relocations
            ),
        );
    }
    if let Some(ms) = m.min_stability
        && min_stability.is_finite()
        && !close(ms, min_stability)
    {
        bad(
            None,
            format!("summary.min_stability is {ms}, the steps give {min_stability}"),
        );
    }
    problems
}
