//! Mutation test of every reader: thousands of mutated scene, OBJ, STL, URDF, script, task and plan
//! files; each is either read or refused with an error, never a panic.

mod common;

use std::path::{Path, PathBuf};

use graspless::io::{load_object, load_scene};
use graspless::plan::Script;
use graspless::planner::Task;
use graspless::verify::load_plan;

fn mutate(rng: &mut common::Rng, bytes: &[u8]) -> Vec<u8> {
    let mut b = bytes.to_vec();
    for _ in 0..1 + rng.below(4) {
        if b.is_empty() {
            b.push(b'0');
        }
        let i = rng.below(b.len());
        match rng.below(7) {
            0 => b[i] = rng.below(256) as u8,
            1 => {
                b.remove(i);
            }
            2 => b.insert(i, b"0123456789.-e[],\"{}= \n"[rng.below(22)]),
            3 => b.truncate(i),
            4 => {
                // Duplicate a span (repeated keys, extra array entries).
                let j = (i + rng.below(64)).min(b.len());
                let span = b[i..j].to_vec();
                b.splice(i..i, span);
            }
            5 => {
                // A number made huge, tiny or not a number.
                let s: &[u8] = [
                    &b"1e308"[..],
                    b"-0",
                    b"nan",
                    b"1e-320",
                    b"99999999999999999999",
                ][rng.below(5)];
                b.splice(i..i, s.iter().copied());
            }
            _ => {
                let j = rng.below(b.len());
                b.swap(i, j);
            }
        }
    }
    b
}

fn run(name: &str, source: &Path, count: usize, read: &dyn Fn(&Path)) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz");
    std::fs::create_dir_all(&dir).unwrap();
    let original = std::fs::read(source).unwrap();
    let mut rng = common::Rng(0xf022 ^ original.len() as u64);
    let ext = source.extension().unwrap().to_string_lossy().to_string();
    let path = dir.join(format!("{name}.{ext}"));
    for k in 0..count {
        let m = mutate(&mut rng, &original);
        std::fs::write(&path, &m).unwrap();
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| read(&path)));
        if r.is_err() {
            let keep = dir.join(format!("{name}_panic_{k}.{ext}"));
            std::fs::write(&keep, &m).unwrap();
            panic!("{name}: mutation {k} panicked; kept as {}", keep.display());
        }
    }
}

fn project(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

#[test]
fn mutated_files_never_panic() {
    let n = 2500;
    let mass = Some(graspless::geometry::MassSpec::Mass(1.0));
    run(
        "scene",
        &project("examples/scenes/case2_pinch.toml"),
        n,
        &|p| {
            let _ = load_scene(p);
        },
    );
    run("obj", &project("models/l_block.obj"), n, &|p| {
        let _ = load_object(p, mass);
    });
    run("stl", &project("models/triangular_prism.stl"), n, &|p| {
        let _ = load_object(p, mass);
    });
    run("urdf", &project("models/box.urdf"), n, &|p| {
        let _ = load_object(p, None);
    });
    // Scripts and tasks name their models relative to themselves: copies point at the project's.
    let models = format!("{}/models/", env!("CARGO_MANIFEST_DIR"));
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz");
    std::fs::create_dir_all(&dir).unwrap();
    let copy = |name: &str, source: &str, prefix: &str| {
        let path = dir.join(name);
        let text = std::fs::read_to_string(project(source)).unwrap();
        std::fs::write(&path, text.replace(prefix, &models)).unwrap();
        path
    };
    let script = copy(
        "script_source.toml",
        "examples/scripts/walk_pivot.toml",
        "../../models/",
    );
    run("script", &script, n, &|p| {
        let _ = Script::load(p);
    });
    let task = copy(
        "task_source.toml",
        "plans/tumble_then_slide.toml",
        "../models/",
    );
    run("task", &task, n, &|p| {
        let _ = Task::load(p);
    });
    run("plan", &project("plans/relocate.plan.json"), n, &|p| {
        if let Ok(plan) = load_plan(p) {
            let _ = graspless::verify::verify_plan(&plan);
        }
    });
}
