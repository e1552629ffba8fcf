//! Models, mass properties, hulls, contact states and the mesh-derived paper cases.

mod common;

use std::path::{Path, PathBuf};

use graspless::geometry::{MassSpec, RigidObject};
use graspless::io::load_object;
use graspless::modes::Mode;
use graspless::plan::{Script, analyse, analyse_instant, place_fingers, resolve_face};
use graspless::states::{ContactParams, Placement, tumble};
use nalgebra::Matrix3;

fn model(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(name)
}

fn object(name: &str, spec: Option<MassSpec>) -> RigidObject {
    load_object(&model(name), spec).unwrap().0
}

fn temp(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("geometry");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn assert_inertia(got: &Matrix3<f64>, diag: [f64; 3]) {
    let want = Matrix3::from_diagonal(&diag.into());
    assert!((got - want).abs().max() < 1e-9, "{got} vs {want}");
}

#[test]
fn paper_inertias_from_meshes() {
    let one = Some(MassSpec::Mass(1.0));
    let c1 = object("cuboid_2x2x1.obj", one);
    assert_inertia(&c1.mass.inertia, [5.0 / 12.0, 5.0 / 12.0, 2.0 / 3.0]);
    let c2 = object("cuboid_1x1x2.obj", one);
    assert_inertia(&c2.mass.inertia, [5.0 / 12.0, 5.0 / 12.0, 1.0 / 6.0]);
    let p = object("pyramid_2x2x2.obj", one);
    assert_inertia(&p.mass.inertia, [7.0 / 20.0, 7.0 / 20.0, 2.0 / 5.0]);
    assert!(p.mass.center_of_mass.norm() < 1e-12);
    // Density instead of mass: 2 x 2 x 1 at 3 kg/m^3 weighs 12 kg.
    let d = object("cuboid_2x2x1.obj", Some(MassSpec::Density(3.0)));
    assert!((d.mass.mass - 12.0).abs() < 1e-9);
}

#[test]
fn hull_faces_edges_and_rest_stability() {
    let one = Some(MassSpec::Mass(1.0));
    for (name, faces, edges, vertices) in [
        ("cuboid_2x2x1.obj", 6, 12, 8),
        ("pyramid_2x2x2.obj", 5, 8, 5),
        ("triangular_prism.stl", 5, 9, 6),
        ("hexagonal_prism.stl", 8, 18, 12),
    ] {
        let o = object(name, one);
        assert_eq!(o.hull.faces.len(), faces, "{name} faces");
        assert_eq!(o.hull.edges.len(), edges, "{name} edges");
        assert_eq!(o.hull.vertices.len(), vertices, "{name} vertices");
        assert!(!o.hulled, "{name} is convex");
        for f in &o.hull.faces {
            // Counter-clockwise about the outward normal.
            let v = &o.hull.vertices;
            let n: nalgebra::Vector3<f64> = (0..f.vertices.len())
                .map(|k| v[f.vertices[k]].cross(&v[f.vertices[(k + 1) % f.vertices.len()]]))
                .sum();
            assert!(n.dot(&f.normal) > 0.0, "{name}: winding");
        }
        // Euler: V - E + F = 2.
        assert_eq!(vertices + faces, edges + 2);
    }
    let c = object("cuboid_2x2x1.obj", one);
    let bottom = resolve_face(&c, "t", None, Some([0.0, 0.0, -1.0])).unwrap();
    assert!((c.hull.faces[bottom].margin - 1.0).abs() < 1e-12);
    let side = resolve_face(&c, "t", None, Some([1.0, 0.0, 0.0])).unwrap();
    assert!((c.hull.faces[side].margin - 0.5).abs() < 1e-12);
    assert!(
        c.hull
            .edges
            .iter()
            .all(|e| (e.rolling_angle - std::f64::consts::FRAC_PI_2).abs() < 1e-12)
    );
    let tri = object("triangular_prism.stl", one);
    let rolls: Vec<f64> = tri
        .hull
        .edges
        .iter()
        .map(|e| e.rolling_angle.to_degrees())
        .collect();
    assert!(
        rolls.iter().any(|a| (a - 120.0).abs() < 1e-6)
            && rolls.iter().any(|a| (a - 90.0).abs() < 1e-6)
    );
}

#[test]
fn urdf_inertial_box_cylinder_and_mesh() {
    let b = object("box.urdf", None);
    assert!((b.mass.mass - 2.0).abs() < 1e-12);
    assert_inertia(
        &b.mass.inertia,
        [
            0.021666666666666667,
            0.03333333333333333,
            0.041666666666666664,
        ],
    );
    assert_eq!(b.hull.faces.len(), 6);
    // The mesh link is resolved next to the URDF and scaled by 0.5.
    let m = object("prism_mesh.urdf", Some(MassSpec::Mass(1.0)));
    assert_eq!(m.hull.faces.len(), 8);
    let r = m
        .hull
        .vertices
        .iter()
        .map(|v| v.xy().norm())
        .fold(0.0, f64::max);
    assert!((r - 0.25).abs() < 1e-6, "radius {r}");
    let cyl = temp(
        "cyl.urdf",
        br#"<robot name="c"><link name="c"><collision><geometry><cylinder radius="0.1" length="0.3"/></geometry></collision></link></robot>"#,
    );
    let c = object(cyl.to_str().unwrap(), Some(MassSpec::Mass(1.0)));
    assert_eq!(c.hull.faces.len(), graspless::io::CYLINDER_SIDES + 2);
    assert!(
        load_object(&cyl, None)
            .unwrap_err()
            .to_string()
            .contains("no mass")
    );
}

#[test]
fn non_convex_mesh_is_hulled_with_a_warning() {
    let (o, warnings) = load_object(&model("l_block.obj"), Some(MassSpec::Mass(1.0))).unwrap();
    assert!(o.hulled);
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].contains("not convex"));
    // Mass properties are those of the L, not of its hull: centre of mass (5/6, 1/2, 5/6).
    let com = o.mass.center_of_mass;
    assert!((com - nalgebra::Vector3::new(5.0 / 6.0, 0.5, 5.0 / 6.0)).norm() < 1e-9);
}

#[test]
fn bad_model_files_are_clear_errors() {
    let cube = std::fs::read(model("cuboid_2x2x1.obj")).unwrap();
    let stl = std::fs::read(model("hexagonal_prism.stl")).unwrap();
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("truncated.stl", stl[..stl.len() / 2].to_vec(), "invalid STL"),
        ("missing_vertex.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n".to_vec(), "OBJ"),
        ("flat.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n".to_vec(), "zero volume"),
        ("nan.obj", String::from_utf8(cube.clone()).unwrap().replacen("v -1.0", "v NaN", 1).into_bytes(), "finite"),
        ("nocollision.urdf", br#"<robot name="r"><link name="a"/></robot>"#.to_vec(), "no link has a <collision>"),
        ("nomesh.urdf", br#"<robot name="r"><link name="a"><collision><geometry><mesh filename="gone.stl"/></geometry></collision></link></robot>"#.to_vec(), "gone.stl does not exist"),
        ("sphere.urdf", br#"<robot name="r"><link name="a"><collision><geometry><sphere radius="1"/></geometry></collision></link></robot>"#.to_vec(), "not a polyhedron"),
        ("model.ply", cube.clone(), "unknown model type"),
    ];
    for (name, bytes, want) in cases {
        let p = temp(name, &bytes);
        let e = load_object(&p, Some(MassSpec::Mass(1.0)))
            .unwrap_err()
            .to_string();
        assert!(e.contains(name) && e.contains(want), "{name}: {e}");
    }
    let e = load_object(Path::new("/nonexistent/x.obj"), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("/nonexistent/x.obj"), "{e}");
}

/// Readers open regular files only and never a material library: an OBJ naming `mtllib
/// /dev/zero` loads its geometry; a link to a device, a FIFO and a directory are refused at once
/// (no read, no hang), for models and for text inputs alike.
#[test]
fn readers_open_regular_files_only() {
    let cube = String::from_utf8(std::fs::read(model("cuboid_2x2x1.obj")).unwrap()).unwrap();
    let with_mtl = temp(
        "mtllib_zero.obj",
        format!("mtllib /dev/zero\nmtllib missing.mtl\nusemtl steel\n{cube}").as_bytes(),
    );
    let (o, _) = load_object(&with_mtl, Some(MassSpec::Mass(1.0))).unwrap();
    assert_eq!(o.hull.faces.len(), 6);
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("readers");
    std::fs::create_dir_all(&dir).unwrap();
    let link = dir.join("zero.obj");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    let fifo = dir.join("fifo.stl");
    let _ = std::fs::remove_file(&fifo);
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    let folder = dir.join("folder.urdf");
    std::fs::create_dir_all(&folder).unwrap();
    let mut paths = vec![link.clone(), folder];
    if made.is_ok_and(|s| s.success()) {
        paths.push(fifo);
    }
    for p in &paths {
        let e = load_object(p, Some(MassSpec::Mass(1.0)))
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a regular file"), "{}: {e}", p.display());
        let e = graspless::io::read_text(p).unwrap_err().to_string();
        assert!(e.contains("not a regular file"), "{}: {e}", p.display());
    }
    // The limit is on the bytes read.
    let big = temp("big.toml", &[b' '; 100]);
    let e = graspless::io::read_bounded(&big, 99, "tests")
        .unwrap_err()
        .to_string();
    assert!(e.contains("larger than 99 bytes"), "{e}");
    assert_eq!(
        graspless::io::read_bounded(&big, 100, "tests")
            .unwrap()
            .len(),
        100
    );
}

fn script(name: &str) -> Script {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/scripts")
        .join(name);
    Script::load(&p).unwrap().0
}

/// Slides of the mesh models reproduce paper cases 1 and 3 (first step of each script).
#[test]
fn slides_from_meshes_reproduce_cases_1_and_3() {
    use Mode::{Force as F, Position as P};
    for (name, modes, z, f) in [
        ("slide_push.toml", [P, P], 0.635, [None, None]),
        ("slide_pinch.toml", [P, F], 2.372, [None, Some(6.48)]),
        ("slide_drag.toml", [F, F], 1.667, [Some(10.0), Some(10.0)]),
        ("pyramid_pinch_x.toml", [P, F], 3.963, [None, Some(10.0)]),
        ("pyramid_pinch_y.toml", [P, F], 2.857, [None, Some(8.92)]),
    ] {
        let s = script(name);
        let plan = analyse(&s, &s.expand(None).unwrap()).unwrap();
        let step = &plan.steps[0];
        assert_eq!(step.modes.as_deref(), Some(&modes[..]), "{name}");
        assert!(
            (step.stability.unwrap() - z).abs() <= 0.005,
            "{name}: {:?}",
            step.stability
        );
        for (g, r) in step.commanded_normal_forces.as_ref().unwrap().iter().zip(f) {
            match (g, r) {
                (Some(g), Some(r)) => assert!((g - r).abs() <= 0.05, "{name}: {g} vs {r}"),
                (None, None) => {}
                _ => panic!("{name}"),
            }
        }
    }
}

/// Tumbling the 1 x 1 x 2 cuboid about its +x bottom edge reproduces paper case 2 at 30 degrees,
/// for both finger placements.
#[test]
fn tumble_from_mesh_reproduces_case_2() {
    use Mode::{Force as F, Position as P};
    let o = object("cuboid_1x1x2.obj", Some(MassSpec::Mass(1.0)));
    let params = ContactParams {
        gravity: 9.8,
        table_friction: 0.2,
        finger_friction: 0.5,
        max_normal_force: 10.0,
        cone_edges: 6,
    };
    let bottom = resolve_face(&o, "t", None, Some([0.0, 0.0, -1.0])).unwrap();
    let side = resolve_face(&o, "t", None, Some([1.0, 0.0, 0.0])).unwrap();
    let start = Placement::resting(&o, bottom, 0.0, [0.0, 0.0]);
    let edge = o.hull.edge_between(bottom, side).unwrap();
    let (instants, end) = tumble(&o, &start, edge, 3).unwrap();
    assert_eq!(instants.len(), 4);
    assert!((instants[1].angle.to_degrees() - 30.0).abs() < 1e-9);
    assert_eq!(end.face("t").unwrap(), side);
    for (points, modes, z, f) in [
        (
            [[0.0, 0.5, 0.5], [0.0, -0.5, 0.5]],
            [P, F],
            2.550,
            Some(8.83),
        ),
        ([[0.0, 0.0, 1.0], [0.5, 0.0, 0.5]], [P, P], 1.184, None),
    ] {
        let fingers = place_fingers(&o, "f", &points).unwrap();
        let (scene, d) = analyse_instant(&o, &fingers, &instants[1], &params).unwrap();
        let g = scene.gravity;
        assert!(
            (g[0] - 4.9).abs() < 1e-9 && (g[2] + 8.487048957).abs() < 1e-6,
            "{g:?}"
        );
        let best = d.best().unwrap();
        assert_eq!(best.modes, modes);
        assert!(
            (best.stability().unwrap() - z).abs() <= 0.005,
            "{:?}",
            best.stability()
        );
        if let Some(f) = f {
            assert!((best.forces().unwrap()[1].unwrap() - f).abs() <= 0.05);
        }
    }
}

/// Kinematic consistency of a scripted plan: sticking contacts stay put in the world, fingers stay
/// above the table, and a pivot keeps its sticking vertex fixed.
#[test]
fn scripted_instants_are_consistent() {
    let s = script("walk_pivot.toml");
    let e = s.expand(None).unwrap();
    for w in e.instants.windows(2) {
        let (a, b) = (&w[0].instant, &w[1].instant);
        for (k, &v) in a.support.iter().enumerate() {
            let sticking = a.velocities[k].norm() == 0.0;
            if sticking
                && b.support.contains(&v)
                && a.primitive != graspless::states::Primitive::Slide
            {
                let pa = graspless::states::to_world(&a.pose, &s.object.hull.vertices[v]);
                let pb = graspless::states::to_world(&b.pose, &s.object.hull.vertices[v]);
                assert!(
                    (pa - pb).norm() < 1e-9,
                    "vertex {v} moved from {pa} to {pb}"
                );
            }
        }
    }
    for inst in &e.instants {
        for &v in &inst.instant.support {
            let p = graspless::states::to_world(&inst.instant.pose, &s.object.hull.vertices[v]);
            assert!(p.z.abs() < 1e-9, "support vertex {v} at height {}", p.z);
        }
        for v in &s.object.hull.vertices {
            assert!(graspless::states::to_world(&inst.instant.pose, v).z > -1e-9);
        }
    }
}

#[test]
fn finger_candidates_lie_inside_faces() {
    let o = object("pyramid_2x2x2.obj", Some(MassSpec::Mass(1.0)));
    assert_eq!(
        graspless::states::finger_candidates(&o, 1).len(),
        o.hull.faces.len()
    );
    let c = graspless::states::finger_candidates(&o, 3);
    // base: 1 + 8 targets x 2 levels = 17; each triangle: 1 + 6 x 2 = 13
    assert_eq!(c.len(), 17 + 4 * 13);
    for f in &c {
        let face = &o.hull.faces[f.face];
        assert!(
            (face.normal.dot(&f.point) - face.height).abs() < 1e-12,
            "on the plane"
        );
        let v = &face.vertices;
        for k in 0..v.len() {
            let (a, b) = (o.hull.vertices[v[k]], o.hull.vertices[v[(k + 1) % v.len()]]);
            assert!(
                (b - a).cross(&(f.point - a)).dot(&face.normal) > 1e-9,
                "strictly inside"
            );
        }
        assert_eq!(f.normal, -face.normal);
    }
}

/// Every scripted plan that is stable passes `verify` (geometry, motions, modes, summary); one that
/// is not is refused for exactly that reason.
#[test]
fn scripted_plans_verify() {
    let mut failed = 0;
    for p in common::project_files("examples/scripts", Some("toml")) {
        let (s, _) = Script::load(&p).unwrap();
        let plan = analyse(&s, &s.expand(None).unwrap()).unwrap();
        let problems = graspless::verify::verify_plan(&plan);
        if plan.status == graspless::plan::PlanStatus::Found {
            assert!(problems.is_empty(), "{}: {problems:?}", p.display());
        } else {
            failed += 1;
            assert!(
                problems.len() == 1 && problems[0].contains("status is no_plan"),
                "{}: {problems:?}",
                p.display()
            );
        }
    }
    assert_eq!(failed, 1, "tumble_pinch is the one unstable example");
}

/// An open mesh (a box without its top) gets the mass properties of its hull, with a warning saying
/// so, instead of the wrong ones of the open surface.
#[test]
fn open_mesh_uses_its_hull_for_mass_properties() {
    let mut obj = String::new();
    for x in [-1.0, 1.0] {
        for y in [-1.0, 1.0] {
            for z in [-0.5, 0.5] {
                obj += &format!("v {x} {y} {z}\n");
            }
        }
    }
    // Vertex (ix, iy, iz) has index 1 + 4 ix + 2 iy + iz; the top face (z = +0.5) is left out.
    obj += "f 1 3 7 5\nf 1 5 6 2\nf 3 4 8 7\nf 1 2 4 3\nf 5 7 8 6\n";
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let path = dir.join("open_box.obj");
    std::fs::write(&path, obj).unwrap();
    let (o, warnings) =
        graspless::io::load_object(&path, Some(graspless::geometry::MassSpec::Mass(1.0))).unwrap();
    assert!(
        warnings.iter().any(|w| w.contains("not a closed")),
        "{warnings:?}"
    );
    assert!(
        o.mass.center_of_mass.norm() < 1e-12,
        "{}",
        o.mass.center_of_mass
    );
    assert!((o.mass.inertia[(2, 2)] - 2.0 / 3.0).abs() < 1e-9);
    assert!((o.mass.inertia[(0, 0)] - 5.0 / 12.0).abs() < 1e-9);
}

/// Meshes that used to be refused or to blow up load, with the faces they have: finely
/// tessellated cylinders (n + 2 faces), a 2 m x 4 mm cone and a 2 mm sheet (thin solids), a
/// 300 x 250 UV sphere (its poles kept), a jittered 100k-triangle ball, and near-coplanar
/// triangles 0.0009 deg apart (merged or kept apart, never a refused face).
#[test]
fn hulls_of_meshes_as_users_have_them() {
    for n in [400, 2000, 5000] {
        let (v, t) = common::prism(n, 0.06, 0.25);
        let p = temp(&format!("prism{n}.obj"), &common::obj_text(&v, &t));
        let o = object_at(&p);
        // Up to 2,000 sides every side is a face; 5,000 sides turn by 0.072 deg, within the
        // planarity tolerance over a few sides, which merge.
        if n <= 2000 {
            assert_eq!(o.hull.faces.len(), n + 2, "{n}-sided prism");
        } else {
            assert!(o.hull.faces.len() > n / 5 && o.hull.faces.len() <= n + 2);
        }
        let exact =
            n as f64 / 2.0 * 0.06f64.powi(2) * (std::f64::consts::TAU / n as f64).sin() * 0.25;
        assert!(
            (o.hull.volume() - exact).abs() < 1e-4 * exact,
            "{n}: volume {} vs {exact}",
            o.hull.volume()
        );
        assert!(!o.hulled);
    }
    let mut cone: Vec<[f64; 3]> = (0..24)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 24.0;
            [a.cos(), a.sin(), 0.0]
        })
        .collect();
    cone.extend([[0.0, 0.0, 0.004], [0.0, 0.0, 0.0]]);
    let tris: Vec<[usize; 3]> = (0..24)
        .flat_map(|k| [[k, (k + 1) % 24, 24], [(k + 1) % 24, k, 25]])
        .collect();
    let o = object_at(&temp("thin_cone.obj", &common::obj_text(&cone, &tris)));
    assert_eq!(o.hull.faces.len(), 25, "24 sides and the base");
    let o = object_at(&model("sheet_300x200x2.obj"));
    assert_eq!(o.hull.faces.len(), 6);
    let (v, t) = common::uv_sphere(300, 250, 0.0);
    let o = object_at(&temp("uv_sphere.obj", &common::obj_text(&v, &t)));
    // Its poles are hull vertices (they were dropped), and most of the points are.
    for z in [1.0, -1.0] {
        let pole = nalgebra::Vector3::new(0.0, 0.0, z) - o.mass.center_of_mass;
        assert!(
            o.hull.vertices.iter().any(|v| (v - pole).norm() < 1e-12),
            "pole {z}"
        );
    }
    assert!(
        o.hull.vertices.len() >= 270 * 249,
        "{}",
        o.hull.vertices.len()
    );
    let (v, t) = common::uv_sphere(250, 201, 0.02);
    assert!(t.len() >= 99_000);
    let o = object_at(&temp("ball_100k.obj", &common::obj_text(&v, &t)));
    assert!(
        o.hull.volume() > 4.0 && o.hull.volume() < 4.3,
        "{}",
        o.hull.volume()
    );
    // A cube whose top face is folded by 5e-7 m at one corner (0.00006 deg).
    let mut v: Vec<[f64; 3]> = (0..8)
        .map(|i| {
            [
                (i & 1) as f64 - 0.5,
                ((i >> 1) & 1) as f64 - 0.5,
                ((i >> 2) & 1) as f64 - 0.5,
            ]
        })
        .collect();
    v[7][2] += 5e-7;
    let t = [
        [0, 2, 3],
        [0, 3, 1],
        [4, 5, 7],
        [4, 7, 6],
        [0, 1, 5],
        [0, 5, 4],
        [2, 6, 7],
        [2, 7, 3],
        [0, 4, 6],
        [0, 6, 2],
        [1, 3, 7],
        [1, 7, 5],
    ];
    let o = object_at(&temp("folded_cube.obj", &common::obj_text(&v, &t)));
    assert!(
        (6..=7).contains(&o.hull.faces.len()),
        "{}",
        o.hull.faces.len()
    );
    // Cubes whose faces are split into k x k squares (as CAD exports them): the points along the
    // edges are no corners, so 6 square faces, 8 vertices (these were refused as "has no area").
    for k in [2, 3, 4] {
        for edge in [0.05, 0.1, 0.3, 2.0] {
            let (v, t) = subdivided_cube(k, edge);
            let o = object_at(&temp(
                &format!("cube_{k}_{edge}.obj"),
                &common::obj_text(&v, &t),
            ));
            assert_eq!(o.hull.faces.len(), 6, "{k} x {k}, {edge} m");
            assert_eq!(o.hull.vertices.len(), 8, "{k} x {k}, {edge} m");
        }
    }
}

/// A closed cube of edge `edge` whose faces are split into `k` x `k` squares (shared vertices).
fn subdivided_cube(k: usize, edge: f64) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let mut v: Vec<[f64; 3]> = Vec::new();
    let mut index = std::collections::HashMap::new();
    let mut id = |p: [f64; 3]| {
        let key = p.map(|c| (c * 1e9).round() as i64);
        *index.entry(key).or_insert_with(|| {
            v.push(p);
            v.len() - 1
        })
    };
    let mut t = Vec::new();
    for axis in 0..3 {
        for side in [-0.5, 0.5] {
            let point = |i: usize, j: usize| {
                let (a, b) = (i as f64 / k as f64 - 0.5, j as f64 / k as f64 - 0.5);
                let mut p = [0.0; 3];
                p[axis] = side;
                p[(axis + 1) % 3] = a;
                p[(axis + 2) % 3] = b;
                p.map(|c| c * edge)
            };
            for i in 0..k {
                for j in 0..k {
                    let q = [
                        point(i, j),
                        point(i + 1, j),
                        point(i + 1, j + 1),
                        point(i, j + 1),
                    ]
                    .map(&mut id);
                    let (a, b) = if side > 0.0 {
                        ([q[0], q[1], q[2]], [q[0], q[2], q[3]])
                    } else {
                        ([q[0], q[2], q[1]], [q[0], q[3], q[2]])
                    };
                    t.push(a);
                    t.push(b);
                }
            }
        }
    }
    (v, t)
}

fn object_at(p: &Path) -> RigidObject {
    load_object(p, Some(MassSpec::Mass(1.0)))
        .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        .0
}

/// Non-convex meshes: fingers only where the real surface is. Generated candidates on the L, T and
/// mug all have material under them, none on a hull face that bridges a gap; a given point there is
/// an input error naming it; a plan whose finger is moved there fails `verify`.
#[test]
fn fingers_only_on_the_real_surface() {
    for name in ["l_block.obj", "t_block.obj", "mug.obj", "hollow_box.obj"] {
        let o = object(name, Some(MassSpec::Mass(1.0)));
        let material = o.material.as_ref().expect("non-convex: material");
        let empty: Vec<usize> = (0..o.hull.faces.len())
            .filter(|&f| material.coverage(&o.hull, f) == 0.0)
            .collect();
        assert_eq!(
            !empty.is_empty(),
            name != "hollow_box.obj",
            "{name}: {empty:?}"
        );
        for grid in 1..=4 {
            let c = graspless::states::finger_candidates(&o, grid);
            assert!(!c.is_empty());
            for f in &c {
                assert!(
                    !empty.contains(&f.face),
                    "{name}: candidate on an empty face"
                );
                assert!(o.has_material(f.face, &f.point), "{name}: {:?}", f.point);
            }
        }
        // A given point on an empty face (its centroid, model frame).
        for &f in &empty {
            let face = &o.hull.faces[f];
            let c = face
                .vertices
                .iter()
                .map(|&i| o.hull.vertices[i])
                .sum::<nalgebra::Vector3<f64>>()
                / face.vertices.len() as f64
                + o.mass.center_of_mass;
            let e = place_fingers(&o, "fingers.candidates", &[[c.x, c.y, c.z]])
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("fingers.candidates[0]") && e.contains("not on the object's surface"),
                "{e}"
            );
        }
    }
    // The T-block plan: its object carries its material; a finger moved onto a bridging face fails.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("plans/t_block_push_turn.plan.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let plan: graspless::plan::Plan = serde_json::from_str(&text).unwrap();
    assert!(plan.object.material.is_some());
    assert!(graspless::verify::verify_plan(&plan).is_empty());
    let o = graspless::verify::plan_object(&plan.object).unwrap();
    let m = o.material.as_ref().unwrap();
    let f = (0..o.hull.faces.len())
        .find(|&f| m.coverage(&o.hull, f) == 0.0)
        .unwrap();
    let face = &o.hull.faces[f];
    let c = face
        .vertices
        .iter()
        .map(|&i| o.hull.vertices[i])
        .sum::<nalgebra::Vector3<f64>>()
        / face.vertices.len() as f64;
    let mut moved = plan.clone();
    for s in &mut moved.steps {
        s.fingers[0].point = [c.x, c.y, c.z];
    }
    let p = graspless::verify::verify_plan(&moved);
    assert!(
        p.iter().any(|m| m.contains("not on the object's surface")),
        "{p:#?}"
    );
}

/// A many-sided face rests on at most `MAX_SUPPORT_CONTACTS` of its vertices, an inscribed polygon:
/// conservative, the stability with them is never above the exact one with every vertex, and on
/// these cases within 5% of it.
#[test]
fn reduced_support_is_conservative() {
    use graspless::geometry::MAX_SUPPORT_CONTACTS;
    use graspless::modes::{Analyzer, DetermineOptions};
    use graspless::states::{FingerPlacement, Primitive, slide};
    for n in [24, 40, 64] {
        let (v, t) = common::prism(n, 0.06, 0.2);
        let o = object_at(&temp(&format!("support{n}.obj"), &common::obj_text(&v, &t)));
        let cap = o
            .hull
            .faces
            .iter()
            .position(|f| f.normal.z < -0.999)
            .unwrap();
        let face = &o.hull.faces[cap];
        assert_eq!(face.vertices.len(), n);
        assert_eq!(face.support.len(), MAX_SUPPORT_CONTACTS.min(n));
        assert!(face.support.iter().all(|s| face.vertices.contains(s)));
        let params = ContactParams {
            gravity: 9.8,
            table_friction: 0.3,
            finger_friction: 0.5,
            max_normal_force: 10.0,
            cone_edges: 6,
        };
        let side = |x: f64, y: f64| {
            let (f, _) = FingerPlacement::snapped(&o, &nalgebra::Vector3::new(x, y, 0.03));
            f
        };
        let fingers = [side(-0.07, 0.0), side(0.0, 0.07)];
        let rest = Placement::resting(&o, cap, 0.0, [0.0, 0.0]);
        let slid = slide(&o, &rest, [1.0, 0.0], 0.1).unwrap().0.remove(0);
        for reduced in [rest.at_rest(&o, Primitive::Rest).unwrap(), slid] {
            let mut exact = reduced.clone();
            exact.support = face.vertices.clone();
            exact.velocities = vec![reduced.velocities[0]; n];
            let z = |i: &graspless::states::Instant| {
                Analyzer::new(i.scene(&o, &fingers, &params).unwrap())
                    .determine(&DetermineOptions::default())
                    .unwrap()
                    .best()
                    .and_then(|c| c.stability())
                    .unwrap_or(0.0)
            };
            let (zr, ze) = (z(&reduced), z(&exact));
            assert!(
                zr <= ze * (1.0 + 1e-6) + 1e-9,
                "{n}-gon: reduced {zr} above exact {ze}"
            );
            assert!(
                zr >= 0.95 * ze,
                "{n}-gon: reduced {zr} far below exact {ze}"
            );
        }
    }
}

/// Mass properties from a mesh scale exactly with the units: every mass 1e-6 to 1e12 times, and a
/// mesh 1e-4 to 1e4 times larger, gives the same principal axes and the inertia times
/// `mass factor x length factor^2`. (parry's principal-axis decomposition has absolute thresholds:
/// computed directly, a 1e-6 kg 1 x 1 x 2 block got its long-axis moment on x, so a plan in
/// milligrams differed from the same plan in kilograms.)
#[test]
fn mass_properties_scale_with_the_units() {
    let reference = object("cuboid_1x1x2.obj", Some(MassSpec::Mass(1.0))).mass;
    let text = std::fs::read_to_string(model("cuboid_1x1x2.obj")).unwrap();
    for (k, s) in [
        (1e-6, 1.0),
        (1e12, 1.0),
        (1e-6, 1e-4),
        (1e12, 1e4),
        (1.0, 1e-4),
    ] {
        let scaled: String = text
            .lines()
            .map(|l| match l.strip_prefix("v ") {
                Some(v) => {
                    let c: Vec<f64> = v.split_whitespace().map(|x| x.parse().unwrap()).collect();
                    format!("v {} {} {}\n", c[0] * s, c[1] * s, c[2] * s)
                }
                None => format!("{l}\n"),
            })
            .collect();
        let p = temp(&format!("cuboid_{k:e}_{s:e}.obj"), scaled.as_bytes());
        let m = object(p.to_str().unwrap(), Some(MassSpec::Mass(k))).mass;
        let want = reference.inertia * (k * s * s);
        let err = (m.inertia - want).abs().max() / want.abs().max();
        assert!(
            err < 1e-12,
            "mass x{k:e}, size x{s:e}: {} vs {want}",
            m.inertia
        );
        assert!((m.mass - k).abs() <= 1e-12 * k);
    }
}

/// Generated grids: on every flat-faced model the full rule (centroid plus `2 n (grid - 1)` points
/// per `n`-gon face), nothing thinned; on a 2,000-sided cylinder bounded (the limit is 2,000) yet all
/// round the rim; no two candidates facing the same side closer than the stated spacing anywhere.
#[test]
fn generated_grids_stay_bounded_on_fine_meshes() {
    use graspless::states::{SPACING_DIVISOR, finger_candidates};
    let mut names: Vec<String> = std::fs::read_dir(model(""))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".obj") || n.ends_with(".stl") || n.ends_with(".urdf"))
        .collect();
    names.sort();
    for name in &names {
        let o = object(name, Some(MassSpec::Mass(1.0)));
        let fine = o.hull.faces.iter().any(|f| f.vertices.len() > 16);
        for grid in 1..=4 {
            let c = finger_candidates(&o, grid);
            let spacing = o.radius() / (SPACING_DIVISOR * grid as f64);
            for (i, a) in c.iter().enumerate() {
                for b in &c[..i] {
                    let apart = (a.point - b.point).norm() >= spacing;
                    let facing = a.normal.dot(&b.normal) <= std::f64::consts::FRAC_1_SQRT_2;
                    assert!(apart || facing, "{name} grid {grid}");
                }
            }
            // Faces narrower than the spacing (the sheet's 2 mm rims, a sphere's) lose points.
            if fine
                || o.material.is_some()
                || name.starts_with("sphere")
                || name.starts_with("sheet")
            {
                continue;
            }
            let full: usize = o
                .hull
                .faces
                .iter()
                .map(|f| 1 + 2 * f.vertices.len() * (grid - 1))
                .sum();
            assert_eq!(c.len(), full, "{name} grid {grid}: nothing thinned");
        }
    }
    let o = object("cylinder_2000.obj", Some(MassSpec::Mass(1.0)));
    for grid in 1..=3 {
        let c = finger_candidates(&o, grid);
        assert!(c.len() <= 2000, "grid {grid}: {} candidates", c.len());
        let mut angles: Vec<f64> = c
            .iter()
            .filter(|f| f.normal.z.abs() < 1e-6)
            .map(|f| f.point.y.atan2(f.point.x))
            .collect();
        angles.sort_by(f64::total_cmp);
        assert!(angles.len() >= 32, "grid {grid}: side candidates");
        let gaps = angles.windows(2).map(|w| w[1] - w[0]);
        let widest = gaps
            .chain([angles[0] + std::f64::consts::TAU - angles[angles.len() - 1]])
            .fold(0.0, f64::max);
        assert!(
            widest.to_degrees() < 12.0,
            "grid {grid}: {:.1} deg gap",
            widest.to_degrees()
        );
    }
}

/// A tumble over an edge whose rolling angle is a fraction of a degree (a 2,000-sided cylinder's
/// sides, 0.18 degrees) lands on the face across that edge, in both directions: the turning axis's
/// sign is chosen by comparing both, not by a threshold that both signs pass.
#[test]
fn tiny_tumbles_land_on_the_face_across_the_edge() {
    let o = object("cylinder_2000.obj", Some(MassSpec::Mass(1.0)));
    let side = (0..o.hull.faces.len())
        .find(|&f| o.hull.faces[f].normal.z.abs() < 1e-9)
        .unwrap();
    let from = Placement::resting(&o, side, 0.3, [0.1, -0.2]);
    let mut landed = 0;
    for (i, e) in o.hull.edges.iter().enumerate() {
        if !e.faces.contains(&side) {
            continue;
        }
        let to = if e.faces[0] == side {
            e.faces[1]
        } else {
            e.faces[0]
        };
        let (_, end) = tumble(&o, &from, i, 3).unwrap();
        let down = end.pose.rotation * o.hull.faces[to].normal;
        assert!(down.z < -1.0 + 1e-12, "edge {i}: face {to} points {down:?}");
        landed += 1;
    }
    assert_eq!(landed, 4);
}

/// A 50,000-sided cylinder as a CAD export writes it (coordinates to 1e-9 m, side quads split in
/// two, caps as fans): rounding leaves cap triangles of 1e-15 m^2 between ones just above the
/// flatness threshold, which were grown into faces of their own and refused ("has no area"). A
/// triangle in a face's plane is part of the face whatever its area: two caps of area pi r^2 (to 1e-4: merged sides drop rim vertices).
#[test]
fn rounded_fine_cylinders_keep_their_caps() {
    let (n, r, l) = (50_000usize, 0.05, 0.2);
    let mut obj = String::new();
    for z in [-l / 2.0, l / 2.0] {
        for k in 0..n {
            let a = std::f64::consts::TAU * (k as f64 + 0.5) / n as f64;
            obj += &format!("v {:.9} {:.9} {z}\n", r * a.cos(), r * a.sin());
        }
    }
    for k in 0..n {
        let (a, b) = (k + 1, (k + 1) % n + 1);
        let (c, d) = (n + (k + 1) % n + 1, n + k + 1);
        obj += &format!("f {a} {b} {c}\nf {a} {c} {d}\n");
    }
    for k in 1..n - 1 {
        obj += &format!(
            "f 1 {} {}\nf {} {} {}\n",
            k + 2,
            k + 1,
            n + 1,
            n + k + 1,
            n + k + 2
        );
    }
    let o = object_at(&temp("cylinder50000.obj", obj.as_bytes()));
    let cap = std::f64::consts::PI * r * r;
    let caps = o
        .hull
        .faces
        .iter()
        .filter(|f| (f.area - cap).abs() < 1e-4 * cap)
        .count();
    let mut a: Vec<f64> = o.hull.faces.iter().map(|f| f.area).collect();
    a.sort_by(|x, y| y.total_cmp(x));
    assert_eq!(caps, 2, "largest {:?} cap {cap}", &a[..4]);
    assert!((o.hull.volume() - cap * l).abs() < 1e-4 * cap * l);
}

/// A mesh over the element limit is refused from its line counts, before it is built (a 155 MB
/// OBJ peaked at 900 MB in the reader before the limit refused it).
#[test]
fn oversized_meshes_are_refused_before_they_are_built() {
    let mut obj = String::with_capacity(17_000_000);
    for _ in 0..2_000_001 {
        obj += "v 0 0 0\n";
    }
    obj += "f 1 2 3\n";
    let e = load_object(&temp("too_many.obj", obj.as_bytes()), None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("at least 2000001 vertices and 1 triangles; at most 2000000"),
        "{e}"
    );
}
