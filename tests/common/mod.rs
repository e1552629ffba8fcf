//! Shared test helpers: the paper's reference values and a random scene generator.
#![allow(dead_code)]

use graspless::mechanics::{ContactInput, Scene};

/// Deterministic xorshift generator, so that scene batches are reproducible without extra crates.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// The diagonal inertia (kg m^2) of a uniform box of half sizes `a, b, c` (m).
fn box_inertia(mass: f64, a: f64, b: f64, c: f64) -> [[f64; 3]; 3] {
    [
        [mass / 3.0 * (b * b + c * c), 0.0, 0.0],
        [0.0, mass / 3.0 * (a * a + c * c), 0.0],
        [0.0, 0.0, mass / 3.0 * (a * a + b * b)],
    ]
}

/// The table contacts at the four bottom corners: sticking (one in three) or sliding in a random
/// horizontal direction.
fn bottom_corners(rng: &mut Rng, a: f64, b: f64, c: f64, mu: f64) -> Vec<ContactInput> {
    let velocity = if rng.below(3) == 0 {
        None
    } else {
        let th = rng.uniform(0.0, std::f64::consts::TAU);
        Some([th.cos(), th.sin(), 0.0])
    };
    [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
        .iter()
        .map(|(sx, sy)| ContactInput {
            point: [sx * a, sy * b, -c],
            normal: [0.0, 0.0, 1.0],
            friction: mu,
            velocity,
            max_normal_force: None,
        })
        .collect()
}

/// A random finger point and inward normal on the +x, -x, +y, -y or +z face (never the bottom
/// face, which touches the table).
fn side_point(rng: &mut Rng, a: f64, b: f64, c: f64) -> ([f64; 3], [f64; 3]) {
    let face = rng.below(5);
    let (u, v) = (rng.uniform(-0.9, 0.9), rng.uniform(-0.9, 0.9));
    match face {
        0 => ([a, u * b, v * c], [-1.0, 0.0, 0.0]),
        1 => ([-a, u * b, v * c], [1.0, 0.0, 0.0]),
        2 => ([u * a, b, v * c], [0.0, -1.0, 0.0]),
        3 => ([u * a, -b, v * c], [0.0, 1.0, 0.0]),
        _ => ([u * a, v * b, c], [0.0, 0.0, -1.0]),
    }
}

/// A random box on a table with `fingers` fingers on its side and top faces: half sizes 0.3-1.2 m,
/// mass 0.5-2 kg, table friction 0.1-0.6 at the four bottom corners (sliding in a random horizontal
/// direction or sticking), finger friction 0.2-0.9, force limit 3-20 N.
pub fn random_box_scene(rng: &mut Rng, fingers: usize) -> Scene {
    let (a, b, c) = (
        rng.uniform(0.3, 1.2),
        rng.uniform(0.3, 1.2),
        rng.uniform(0.3, 1.2),
    );
    let mass = rng.uniform(0.5, 2.0);
    let mu_env = rng.uniform(0.1, 0.6);
    let env = bottom_corners(rng, a, b, c, mu_env);
    let fingers: Vec<ContactInput> = (0..fingers)
        .map(|_| {
            let (point, normal) = side_point(rng, a, b, c);
            ContactInput {
                point,
                normal,
                friction: rng.uniform(0.2, 0.9),
                velocity: None,
                max_normal_force: Some(rng.uniform(3.0, 20.0)),
            }
        })
        .collect();
    let inertia = box_inertia(mass, a, b, c);
    Scene::new(mass, inertia, [0.0, 0.0, -9.8], None, 6, &env, &fingers).expect("valid scene")
}

/// The files in the project folder `dir` (e.g. `"plans"`), optionally only those ending in `.ext`,
/// sorted by path.
pub fn project_files(dir: &str, ext: Option<&str>) -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut v: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && ext.is_none_or(|x| p.extension().is_some_and(|e| e == x)))
        .collect();
    v.sort();
    v
}

/// The expected plan of a task of `plans/` by name (`plans/NAME.plan.json`).
#[allow(dead_code)]
pub fn plans_plan(name: &str) -> graspless::plan::Plan {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("plans")
        .join(format!("{name}.plan.json"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A task of `plans/` by name, edited before it is resolved.
pub fn plans_task(
    name: &str,
    edit: impl Fn(&mut graspless::io::TaskSpec),
) -> graspless::planner::Task {
    task_in("plans", name, edit)
}

/// A task of `dir` (relative to the repository) by name, edited before it is resolved.
#[allow(dead_code)]
pub fn task_in(
    dir: &str,
    name: &str,
    edit: impl Fn(&mut graspless::io::TaskSpec),
) -> graspless::planner::Task {
    use graspless::io::{parse, read_text};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let path = dir.join(format!("{name}.toml"));
    let mut spec: graspless::io::TaskSpec = parse(&path, &read_text(&path).unwrap()).unwrap();
    edit(&mut spec);
    graspless::planner::Task::from_spec(&spec, &dir).unwrap()
}

/// A random valid box scene over extreme ranges: sizes 1e-3 to 10 m, mass 1e-3 to 1e3 kg, friction
/// 0.01 to 2, force limits 1e-2 to 1e4 N, 3 to 16 cone edges, 1 to 6 fingers on the sides and top;
/// the table contacts at the bottom corners stick or slide in a random direction.
#[allow(dead_code)]
pub fn extreme_box_scene(rng: &mut Rng) -> Scene {
    extreme_box_in_units(rng, 1.0, 1.0, 1.0)
}

/// [`extreme_box_scene`] in random units as well: masses times 1e-3 to 1e9 (so 1e-6 to 1e12 kg),
/// lengths times 0.1 to 1e3 and 1e-1 to 1e-3 (so sizes 1e-4 to 1e4 m), gravity times 1e-6 to 1e4,
/// forces times the mass and gravity factors.
#[allow(dead_code)]
pub fn extreme_scene_in_any_units(rng: &mut Rng) -> Scene {
    let k = 10f64.powf(rng.uniform(-3.0, 9.0));
    let s = 10f64.powf(rng.uniform(-1.0, 3.0));
    let q = 10f64.powf(rng.uniform(-6.0, 4.0));
    extreme_box_in_units(rng, k, s, q)
}

fn extreme_box_in_units(rng: &mut Rng, k: f64, scale: f64, q: f64) -> Scene {
    let s = 10f64.powf(rng.uniform(-3.0, 1.0)) * scale;
    let (a, b, c) = (
        s * rng.uniform(0.3, 1.2),
        s * rng.uniform(0.3, 1.2),
        s * rng.uniform(0.3, 1.2),
    );
    let mass = 10f64.powf(rng.uniform(-3.0, 3.0)) * k;
    let mu_env = rng.uniform(0.01, 2.0);
    let env = bottom_corners(rng, a, b, c, mu_env);
    let n = 1 + rng.below(6);
    let fingers: Vec<ContactInput> = (0..n)
        .map(|_| {
            let (point, normal) = side_point(rng, a, b, c);
            ContactInput {
                point,
                normal,
                friction: rng.uniform(0.01, 2.0),
                velocity: None,
                max_normal_force: Some(10f64.powf(rng.uniform(-2.0, 4.0)) * k * q),
            }
        })
        .collect();
    let edges = 3 + rng.below(14);
    let inertia = box_inertia(mass, a, b, c);
    Scene::new(
        mass,
        inertia,
        [0.0, 0.0, -9.8 * q],
        None,
        edges,
        &env,
        &fingers,
    )
    .expect("valid scene")
}

/// Writes a mesh as OBJ text.
pub fn obj_text(v: &[[f64; 3]], t: &[[usize; 3]]) -> Vec<u8> {
    let mut s = String::new();
    for p in v {
        s += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for f in t {
        s += &format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    s.into_bytes()
}

/// A closed prism of `n` sides (radius `r`, length `l`, axis z).
pub fn prism(n: usize, r: f64, l: f64) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let mut v = Vec::new();
    for z in [-l / 2.0, l / 2.0] {
        for k in 0..n {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            v.push([r * a.cos(), r * a.sin(), z]);
        }
    }
    let mut t = Vec::new();
    for k in 0..n {
        let (a, b) = (k, (k + 1) % n);
        t.push([a, b, n + b]);
        t.push([a, n + b, n + a]);
    }
    for k in 1..n - 1 {
        t.push([0, k + 1, k]);
        t.push([n, n + k, n + k + 1]);
    }
    (v, t)
}

/// A closed UV sphere (`sectors` x `rings`), radii varied by `jitter` (relative, seeded).
pub fn uv_sphere(sectors: usize, rings: usize, jitter: f64) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let mut rng = Rng(7);
    let mut v = vec![[0.0, 0.0, 1.0]];
    for i in 1..rings {
        let th = std::f64::consts::PI * i as f64 / rings as f64;
        for j in 0..sectors {
            let ph = std::f64::consts::TAU * j as f64 / sectors as f64;
            let r = 1.0 + jitter * (rng.below(1000) as f64 / 1000.0 - 0.5);
            v.push([
                r * th.sin() * ph.cos(),
                r * th.sin() * ph.sin(),
                r * th.cos(),
            ]);
        }
    }
    v.push([0.0, 0.0, -1.0]);
    let s = v.len() - 1;
    let mut t: Vec<[usize; 3]> = (0..sectors)
        .map(|j| [0, 1 + j, 1 + (j + 1) % sectors])
        .collect();
    for i in 0..rings - 2 {
        for j in 0..sectors {
            let (a, b) = (1 + i * sectors + j, 1 + i * sectors + (j + 1) % sectors);
            t.push([a, a + sectors, b + sectors]);
            t.push([a, b + sectors, b]);
        }
    }
    let last = 1 + (rings - 2) * sectors;
    t.extend((0..sectors).map(|j| [s, last + (j + 1) % sectors, last + j]));
    (v, t)
}
