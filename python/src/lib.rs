//! `graspless._native`: the library's entry points for Python. Every function takes its input as a
//! file path or as JSON text (a dict serialised by the Python package, with the directory that
//! relative model paths are read from), releases the GIL while it works (and stops on Ctrl-C, see
//! [`interruptible`]), and returns JSON text in the
//! same schema as the files and the command line's `--json`. Errors raise `GrasplessError` with the
//! command line's one-line message (file, field and contact index included).

use std::path::{Path, PathBuf};

use graspless_core::io::{
    ModesReport, SceneSpec, ScriptSpec, TaskSpec, load_scene, parse, to_json,
};
use graspless_core::modes::{Analyzer, DetermineOptions};
use graspless_core::plan::{Plan, Script, analyse};
use graspless_core::planner::Task;
use graspless_core::verify::{check_structure, load_plan, plan_problems, task_problems};
use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;

create_exception!(
    _native,
    GrasplessError,
    PyValueError,
    "Bad input or an error: the one-line message the command line prints (exit code 2)."
);

fn err(e: graspless_core::Error) -> PyErr {
    GrasplessError::new_err(e.to_string())
}

/// Run `work` on a thread of its own with the GIL released, while this thread checks for signals
/// every 20 ms. On Ctrl-C (or any signal handler raising) the library is asked to stop
/// ([`graspless_core::interrupt`]: at the points where it checks its time limit), the work is
/// waited for, and the handler's exception (`KeyboardInterrupt`) is raised. The request stops
/// every call running in the process: a call in another thread that overlapped it raises
/// `KeyboardInterrupt` too, instead of returning what the stop made of its result (a plan that
/// reads as stopped by its time limit).
fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> graspless_core::Result<T> + Send,
) -> PyResult<T> {
    let requests = graspless_core::interrupt::requests();
    let overlapped = || {
        (graspless_core::interrupt::requests() != requests).then(|| {
            PyKeyboardInterrupt::new_err(
                "stopped: a Ctrl-C (in another thread's graspless call) stopped this call too",
            )
        })
    };
    std::thread::scope(|s| {
        let handle = s.spawn(work);
        while !handle.is_finished() {
            if let Err(signal) = py.check_signals() {
                graspless_core::interrupt::request();
                let _ = handle.join();
                graspless_core::interrupt::clear();
                return Err(signal);
            }
            py.allow_threads(|| std::thread::sleep(std::time::Duration::from_millis(20)));
        }
        let joined = handle.join();
        if let Some(e) = overlapped() {
            return Err(e);
        }
        match joined {
            Ok(result) => result.map_err(err),
            Err(_) => Err(GrasplessError::new_err(
                "internal error: the computation panicked",
            )),
        }
    })
}

fn json_err(e: serde_json::Error) -> PyErr {
    GrasplessError::new_err(format!("cannot write JSON: {e}"))
}

/// Where an input comes from: a file, or JSON text with the directory its relative paths start at.
enum Source {
    File(PathBuf),
    Text { json: String, base: PathBuf },
}

impl Source {
    fn of(path: Option<PathBuf>, json: Option<String>, base: Option<PathBuf>) -> PyResult<Source> {
        match (path, json) {
            (Some(p), None) => Ok(Source::File(p)),
            (None, Some(json)) => Ok(Source::Text {
                json,
                base: base.unwrap_or_else(|| PathBuf::from(".")),
            }),
            _ => Err(GrasplessError::new_err(
                "give either a file path or a dict, not both or neither",
            )),
        }
    }

    /// The name errors and reports use for a dict input.
    const DICT: &'static str = "<dict>.json";

    /// A dict's schema error reads as a file's, without the position in the one-line JSON text
    /// it was serialised to (which means nothing to the caller).
    fn spec<T: serde::de::DeserializeOwned>(json: &str) -> graspless_core::Result<T> {
        parse(Path::new(Source::DICT), json).map_err(|e| match e {
            graspless_core::Error::Syntax { path, message } => graspless_core::Error::Syntax {
                path,
                message: dict_message(&message),
            },
            e => e,
        })
    }
}

/// `message` without a leading `line L, column C: `, and with JSON's "trailing characters" of a
/// fixed-length array said as a file's reader says it.
fn dict_message(message: &str) -> String {
    let rest = message
        .strip_prefix("line ")
        .and_then(|m| m.split_once(", column "))
        .and_then(|(line, m)| {
            let (column, rest) = m.split_once(": ")?;
            let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
            (digits(line) && digits(column)).then_some(rest)
        })
        .unwrap_or(message);
    match rest.strip_suffix("trailing characters") {
        Some(field) if field.starts_with("field ") => {
            format!("{field}has more elements than it takes")
        }
        _ => rest.to_string(),
    }
}

/// `modes`: the determination of one scene as `graspless modes --json` reports it.
#[pyfunction]
#[pyo3(signature = (path=None, json=None, all=false))]
fn modes(
    py: Python<'_>,
    path: Option<PathBuf>,
    json: Option<String>,
    all: bool,
) -> PyResult<String> {
    let source = Source::of(path, json, None)?;
    interruptible(py, move || {
        let (name, scene) = match &source {
            Source::File(p) => (p.display().to_string(), load_scene(p)?),
            Source::Text { json, .. } => (
                Source::DICT.to_string(),
                Source::spec::<SceneSpec>(json)?.to_scene()?,
            ),
        };
        let d = Analyzer::new(scene).determine(&DetermineOptions {
            exhaustive: all,
            ..Default::default()
        })?;
        Ok(ModesReport::new(name, &d))
    })
    .and_then(|r: ModesReport| to_json(&r, false).map_err(json_err))
}

/// `run`: the plan of a scripted motion (JSON of the plan file).
#[pyfunction]
#[pyo3(signature = (path=None, json=None, base=None))]
fn run(
    py: Python<'_>,
    path: Option<PathBuf>,
    json: Option<String>,
    base: Option<PathBuf>,
) -> PyResult<String> {
    let source = Source::of(path, json, base)?;
    let plan = interruptible(py, move || {
        let (script, _warnings) = match &source {
            Source::File(p) => Script::load(p)?,
            Source::Text { json, base } => {
                Script::from_spec(&Source::spec::<ScriptSpec>(json)?, base, "script")?
            }
        };
        let expansion = script.expand(None)?;
        analyse(&script, &expansion)
    })?;
    to_json(&plan, false).map_err(json_err)
}

fn task_of(source: &Source) -> graspless_core::Result<Task> {
    match source {
        Source::File(p) => Task::load(p),
        Source::Text { json, base } => Task::from_spec(&Source::spec::<TaskSpec>(json)?, base),
    }
}

/// `plan`: plan a task (JSON of the plan file; status `no_plan` with its reason when none).
#[pyfunction]
#[pyo3(signature = (path=None, json=None, base=None))]
fn plan(
    py: Python<'_>,
    path: Option<PathBuf>,
    json: Option<String>,
    base: Option<PathBuf>,
) -> PyResult<String> {
    let source = Source::of(path, json, base)?;
    let plan = interruptible(py, move || {
        let task = task_of(&source)?;
        graspless_core::planner::plan(&task, &mut |_| {}).map(|(p, _)| p)
    })?;
    to_json(&plan, false).map_err(json_err)
}

fn plan_of(source: &Source) -> graspless_core::Result<Plan> {
    match source {
        Source::File(p) => load_plan(p),
        Source::Text { json, .. } => {
            let plan: Plan = Source::spec(json)?;
            check_structure(&plan)?;
            Ok(plan)
        }
    }
}

/// `verify`: every problem of a plan (and, with a task, of the plan against it) as a JSON list of
/// `{field, message}` records (empty: verified).
#[pyfunction]
#[pyo3(signature = (path=None, json=None, task_path=None, task_json=None, base=None))]
fn verify(
    py: Python<'_>,
    path: Option<PathBuf>,
    json: Option<String>,
    task_path: Option<PathBuf>,
    task_json: Option<String>,
    base: Option<PathBuf>,
) -> PyResult<String> {
    let source = Source::of(path, json, None)?;
    let task = match (task_path, task_json) {
        (None, None) => None,
        (p, j) => Some(Source::of(p, j, base)?),
    };
    let problems = interruptible(py, move || {
        let plan = plan_of(&source)?;
        Ok(match &task {
            Some(t) => task_problems(&plan, &task_of(t)?),
            None => plan_problems(&plan),
        })
    })?;
    to_json(&problems, false).map_err(json_err)
}

/// `show`: draw a plan to `output` (`.html`: the 3D viewer; `.svg`: the storyboard).
#[pyfunction]
#[pyo3(signature = (output, path=None, json=None))]
fn show(
    py: Python<'_>,
    output: PathBuf,
    path: Option<PathBuf>,
    json: Option<String>,
) -> PyResult<()> {
    let source = Source::of(path, json, None)?;
    interruptible(py, move || {
        let plan = plan_of(&source)?;
        let view = graspless_core::show::View::of(&plan)?;
        let text = match output.extension().and_then(|e| e.to_str()) {
            Some("html") => graspless_core::show::html(&view),
            Some("svg") => graspless_core::show::storyboard(&view),
            _ => {
                return Err(graspless_core::Error::invalid(
                    "output",
                    format!(
                        "{}: the extension must be .html (viewer) or .svg (storyboard)",
                        output.display()
                    ),
                ));
            }
        };
        graspless_core::io::write_atomic(&output, text.as_bytes())
    })
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("GrasplessError", m.py().get_type::<GrasplessError>())?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(verify, m)?)?;
    m.add_function(wrap_pyfunction!(show, m)?)?;
    Ok(())
}
