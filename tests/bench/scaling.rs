//! How the planner scales: `cargo bench --bench scaling`.
//!
//! For a 0.3 m cube, a 12-sided cylinder lying on its side and an irregular 12-point rock, with the
//! default primitives and limits (2 fingers, grid 2): the goal face is the one the object rests on
//! after `k` tumbles rolling towards +x (`k` = 0..4 face changes), and the goal position is `n`
//! object lengths (twice the radius) along +x from the start (`n` = 1, 2, 5, 10). Prints seconds, states expanded,
//! the cost, the finger-free lattice optimum beside it, and the heuristic's weight at the end
//! (1: plain A*, optimal for the lattice; 3: weighted).

use std::path::Path;
use std::time::Instant;

use graspless::io::TaskSpec;
use graspless::planner::{Lattice, Search, Task};
use graspless::states::{EdgeRef, Motion, Placement, to_world};

struct Object {
    name: &'static str,
    model: &'static str,
    mass: f64,
    max_force: f64,
    /// The start face, as `down = [..]` or `face = N`.
    start: &'static str,
}

const OBJECTS: [Object; 3] = [
    Object {
        name: "cube 0.3 m",
        model: "cube_300mm.obj",
        mass: 1.0,
        max_force: 20.0,
        start: "down = [0.0, 0.0, -1.0]",
    },
    Object {
        name: "cylinder 12",
        model: "cylinder_12.obj",
        mass: 0.5,
        max_force: 12.0,
        start: "down = [0.0, -1.0, 0.0]",
    },
    Object {
        name: "rock 12",
        model: "rock_12.obj",
        mass: 0.8,
        max_force: 20.0,
        start: "face = 6",
    },
];

/// Where the object starts (m along x): ten lengths of the cube stay on the table's reach.
const START_X: f64 = -2.5;

fn spec(o: &Object, goal_face: usize, x: f64) -> TaskSpec {
    let text = format!(
        r#"
name = "scaling"
[object]
model = "{}"
mass = {}
[environment]
gravity = 9.8
friction = 0.5
[fingers]
count = 2
friction = 0.6
max_normal_force = {}
grid = 2
[start]
{}
position = [{START_X}, 0.0]
[goal]
face = {goal_face}
position = [{}, 0.0]
position_tolerance = 0.03
[planner]
min_stability = 0.05
"#,
        o.model,
        o.mass,
        o.max_force,
        o.start,
        START_X + x
    );
    toml::from_str(&text).unwrap()
}

/// The face down after `k` tumbles about the support edge furthest along +x, from `face`.
fn face_after(task: &Task, face: usize, k: usize) -> usize {
    let obj = &task.object;
    let mut at = Placement::resting(obj, face, 0.0, [0.0, 0.0]);
    for _ in 0..k {
        let f = at.face("scaling").unwrap();
        let edge = (0..obj.hull.edges.len())
            .filter(|&e| obj.hull.edges[e].faces.contains(&f))
            .max_by(|&a, &b| {
                let x = |e: usize| {
                    let [p, q] = obj.hull.edges[e].vertices.map(|v| obj.hull.vertices[v]);
                    to_world(&at.pose, &((p + q) / 2.0)).x
                };
                x(a).total_cmp(&x(b))
            })
            .unwrap();
        let tumble = Motion::Tumble {
            edge: EdgeRef::Index(edge),
            substeps: 1,
        };
        at = tumble.apply(obj, &at).unwrap().to;
    }
    at.face("scaling").unwrap()
}

fn main() {
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    println!("planner scaling (default primitives and limits, 2 fingers, grid 2, release build)");
    println!(
        "{:<12} {:>7} {:>9} | {:>8} {:>9} {:>8} {:>8} {:>6}",
        "object", "changes", "lengths", "seconds", "expanded", "cost", "lattice", "weight"
    );
    for o in &OBJECTS {
        let base = Task::from_spec(&spec(o, 0, 0.5), &models).unwrap();
        let start = base.start.0;
        let length = 2.0 * base.object.radius();
        for k in 0..=4 {
            let goal = face_after(&base, start, k);
            for n in [1usize, 2, 5, 10] {
                let task = Task::from_spec(&spec(o, goal, n as f64 * length), &models).unwrap();
                let t = Instant::now();
                let r = Search::new(&task).run(&mut |_| {}).unwrap();
                let seconds = t.elapsed().as_secs_f64();
                let cost = r
                    .found
                    .as_ref()
                    .map_or("-".to_string(), |f| format!("{:.4}", f.path.cost));
                let lattice = Lattice::new(&task)
                    .optimum(200_000)
                    .map_or("-".to_string(), |c| format!("{c:.4}"));
                println!(
                    "{:<12} {:>7} {:>9} | {:>8.3} {:>9} {:>8} {:>8} {:>6}",
                    o.name, k, n, seconds, r.stats.expanded, cost, lattice, r.weight
                );
            }
        }
    }
}
