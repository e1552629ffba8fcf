//! Many tasks at once: the task files a batch names, a shard of them for one job of a job array, and
//! the tasks planned in parallel on rayon's pool (the planner's own parallel maps share its threads).
//!
//! Every task is planned as `graspless plan` plans it alone, so a batch's plans equal the single
//! runs' (except the `seconds`): nothing in the search depends on the thread count. A task's time
//! limit (`planner.time_limit_s`) is wall time, though, and tasks planned side by side share the
//! cores, so a task that stops at its time limit alone may stop earlier in a batch.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::plan::Plan;
use crate::planner::Task;

/// Most task files one batch takes.
pub const MAX_BATCH_TASKS: usize = 100_000;

/// One job's part of a batch: the tasks at positions `index, index + count, ...` (1-based) of the
/// batch's list, so that `count` jobs with `index = 1..=count` split it with no coordination.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which part, `1..=count`.
    pub index: usize,
    /// How many parts.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// `I/N` with `1 <= I <= N <= 100000`.
    fn from_str(s: &str) -> std::result::Result<Shard, String> {
        let bad = || format!("expected I/N with 1 <= I <= N <= {MAX_BATCH_TASKS}, got `{s}`");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if index == 0 || index > count || count > MAX_BATCH_TASKS {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// This shard's items, in their order.
    pub fn select<T: Clone>(&self, items: &[T]) -> Vec<T> {
        items
            .iter()
            .skip(self.index - 1)
            .step_by(self.count)
            .cloned()
            .collect()
    }
}

/// The task files of a batch: each file as given, each directory as its `*.toml` files sorted by
/// name (entries that are not files, such as a directory or a dangling link named `x.toml`, are
/// skipped). Refused: an input that is neither, more than [`MAX_BATCH_TASKS`] tasks, and, with
/// `unique_names` (plans written to one directory), two tasks of the same file name.
pub fn task_files(inputs: &[PathBuf], unique_names: bool) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(input)
                .map_err(|error| Error::Io {
                    path: input.clone(),
                    error,
                })?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "toml"))
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(Error::invalid(
                    "tasks",
                    format!("{} holds no task files (*.toml)", input.display()),
                ));
            }
            files.extend(found);
        } else if input.is_file() {
            files.push(input.clone());
        } else {
            return Err(Error::invalid(
                "tasks",
                format!("{}: no such file or directory", input.display()),
            ));
        }
        if files.len() > MAX_BATCH_TASKS {
            return Err(Error::invalid(
                "tasks",
                format!(
                    "more than {MAX_BATCH_TASKS} task files in one batch; split it with --shard"
                ),
            ));
        }
    }
    if !unique_names {
        return Ok(files);
    }
    let mut stems: Vec<(String, &PathBuf)> = files.iter().map(|f| (stem(f), f)).collect();
    stems.sort();
    if let Some(w) = stems.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(Error::invalid(
            "tasks",
            format!(
                "{} and {} have the same name; their plans would overwrite each other",
                w[0].1.display(),
                w[1].1.display()
            ),
        ));
    }
    Ok(files)
}

/// The name a task file's plan is written under: its file name without `.toml`.
pub fn stem(task: &Path) -> String {
    task.file_stem()
        .map_or_else(|| "task".into(), |s| s.to_string_lossy().into_owned())
}

/// A planned task of a batch.
#[derive(Debug)]
pub struct BatchItem {
    /// The task file.
    pub task: PathBuf,
    /// The plan (status `found` or `no_plan`), or why the task could not be planned (bad input).
    pub outcome: Result<Plan>,
    /// The task as loaded (`None` when the file could not be), for comparisons after planning.
    pub loaded: Option<Task>,
    /// Wall time of this task, loading included (s).
    pub seconds: f64,
}

/// Plan every task file, in parallel; the items are in the order of `tasks`.
pub fn plan_batch(tasks: &[PathBuf]) -> Vec<BatchItem> {
    tasks
        .par_iter()
        .map(|path| {
            let clock = Instant::now();
            let (outcome, loaded) = match Task::load(path) {
                Ok(task) => (
                    crate::planner::plan(&task, &mut |_| {}).map(|(p, _)| p),
                    Some(task),
                ),
                Err(e) => (Err(e), None),
            };
            BatchItem {
                task: path.clone(),
                outcome,
                loaded,
                seconds: clock.elapsed().as_secs_f64(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::Shard;

    #[test]
    fn shards_partition_a_batch() {
        let items: Vec<usize> = (0..23).collect();
        for count in 1..8 {
            let mut all: Vec<usize> = (1..=count)
                .flat_map(|index| Shard { index, count }.select(&items))
                .collect();
            all.sort();
            assert_eq!(all, items);
        }
        assert_eq!("2/3".parse::<Shard>().unwrap().select(&items)[..2], [1, 4]);
        for bad in ["0/3", "4/3", "1/0", "a/2", "3", "1/100001", "-1/2"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
