//! `graspless plan A.toml B.toml ... --out-dir DIR` and `graspless check DIR`: many tasks planned in
//! parallel, one plan file each and a summary; re-planned against their expected plans.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use serde::Serialize;

use super::Outcome;
use super::terminal::{self, say};
use graspless::io::write_atomic;
use graspless::plan::{Plan, PlanStatus, StopKind};
use graspless::planner::{BatchItem, Shard, Task, plan_batch, stem, task_files};
use graspless::verify::{Verdict, check_against, load_plan};

/// The format tag of a batch summary (`summary.json`, `plan --out-dir --json`, `check --json`).
const SUMMARY_FORMAT: &str = "graspless-batch/1";

#[derive(Debug, Args)]
pub(crate) struct CheckArgs {
    /// Task files or directories of them (`*.toml`); each task's expected plan is the
    /// `NAME.plan.json` beside its `NAME.toml`.
    #[arg(required = true, value_name = "TASKS")]
    tasks: Vec<PathBuf>,
    /// Accept the new plans: write `NAME.plan.json` for every task that differs or has none.
    #[arg(long)]
    bless: bool,
    /// Only every N-th task, starting at the I-th (1-based), for one job of a job array.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// Print the records as JSON on stdout instead of the table.
    #[arg(long)]
    json: bool,
}

/// One task of a batch as the summary records it.
#[derive(Debug, Serialize)]
struct Record {
    /// The task file.
    task: String,
    /// `found`, `no_plan` or `error` (the task could not be planned: bad input).
    status: &'static str,
    /// The plan file written (`plan --out-dir`), if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    plan: Option<String>,
    /// The plan's cost (null without a plan).
    cost: Option<f64>,
    /// Steps of the plan.
    steps: usize,
    /// `infeasible` or `budget` for a `no_plan`.
    reason: Option<StopKind>,
    /// The no-plan reason or the error, in words.
    detail: Option<String>,
    /// `check`: `same`, `regressed` or `new` (absent for errors and for `plan`).
    #[serde(skip_serializing_if = "Option::is_none")]
    verdict: Option<Verdict>,
    /// `check`: what differs or does not check out, one line each.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    problems: Vec<String>,
    /// `check --bless`: the expected plan was written.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    blessed: bool,
    /// Wall time of the task (s, 3 decimals).
    seconds: f64,
}

#[derive(Debug, Serialize)]
struct Summary {
    format: &'static str,
    /// Tasks planned (this shard's).
    tasks: usize,
    found: usize,
    no_plan: usize,
    errors: usize,
    /// `check` only: tasks whose plan differs, and tasks without an expected plan.
    #[serde(skip_serializing_if = "Option::is_none")]
    regressed: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    new: Option<usize>,
    /// Wall time of the whole batch (s).
    seconds: f64,
    records: Vec<Record>,
}

impl Record {
    fn of(item: &BatchItem) -> Record {
        let (status, cost, steps, reason, detail) = match &item.outcome {
            Ok(p) => (
                match p.status {
                    PlanStatus::Found => "found",
                    PlanStatus::NoPlan => "no_plan",
                },
                p.summary.cost,
                p.steps.len(),
                p.summary.no_plan.as_ref().map(|n| n.reason),
                p.summary.no_plan.as_ref().map(|n| n.detail.clone()),
            ),
            Err(e) => ("error", None, 0, None, Some(e.to_string())),
        };
        Record {
            task: item.task.display().to_string(),
            status,
            plan: None,
            cost,
            steps,
            reason,
            detail,
            verdict: None,
            problems: Vec::new(),
            blessed: false,
            seconds: (item.seconds * 1000.0).round() / 1000.0,
        }
    }
}

fn summary(records: Vec<Record>, clock: Instant) -> Summary {
    let count = |s: &str| records.iter().filter(|r| r.status == s).count();
    Summary {
        format: SUMMARY_FORMAT,
        tasks: records.len(),
        found: count("found"),
        no_plan: count("no_plan"),
        errors: count("error"),
        regressed: None,
        new: None,
        seconds: (clock.elapsed().as_secs_f64() * 1000.0).round() / 1000.0,
        records,
    }
}

/// The tasks of a batch, this shard's.
fn selected(inputs: &[PathBuf], shard: Option<Shard>, unique_names: bool) -> Result<Vec<PathBuf>> {
    let all = task_files(inputs, unique_names)?;
    Ok(match shard {
        Some(s) => s.select(&all),
        None => all,
    })
}

/// The tasks planned in parallel (saying so on stderr), and when the batch started.
fn planned(tasks: &[PathBuf], doing: &str) -> (Vec<BatchItem>, Instant) {
    let clock = Instant::now();
    say!(
        "{doing} {} task{} on {} threads",
        tasks.len(),
        if tasks.len() == 1 { "" } else { "s" },
        rayon::current_num_threads()
    );
    (plan_batch(tasks), clock)
}

/// `plan` with several tasks, a directory or `--out-dir`.
pub(crate) fn plan_many(
    inputs: &[PathBuf],
    out_dir: &Path,
    shard: Option<Shard>,
    json: bool,
) -> Result<Outcome> {
    if out_dir.exists() && !out_dir.is_dir() {
        anyhow::bail!("--out-dir: {} is not a directory", out_dir.display());
    }
    let tasks = selected(inputs, shard, true)?;
    std::fs::create_dir_all(out_dir)
        .with_context(|| format!("--out-dir: cannot create {}", out_dir.display()))?;
    let (items, clock) = planned(&tasks, "planning");
    let mut records = Vec::with_capacity(items.len());
    for item in &items {
        let mut r = Record::of(item);
        if let Ok(plan) = &item.outcome {
            // A plan that cannot be written is that task's error; the others are still written.
            let path = out_dir.join(format!("{}.plan.json", stem(&item.task)));
            match plan_json(plan).and_then(|t| Ok(write_atomic(&path, t.as_bytes())?)) {
                Ok(()) => r.plan = Some(path.display().to_string()),
                Err(e) => {
                    r.status = "error";
                    r.detail = Some(format!("{e:#}"));
                }
            }
        }
        records.push(r);
    }
    let s = summary(records, clock);
    let text = graspless::io::to_json(&s, true)? + "\n";
    report(&s, json, &text)?;
    write_atomic(&out_dir.join("summary.json"), text.as_bytes())?;
    Ok(outcome(&s, s.no_plan > 0))
}

/// `check`: re-plan every task that has an expected plan and compare.
pub(crate) fn check(args: &CheckArgs) -> Result<Outcome> {
    let tasks = selected(&args.tasks, args.shard, false)?;
    let (items, clock) = planned(&tasks, "checking");
    let mut records = Vec::with_capacity(items.len());
    for item in &items {
        let mut r = Record::of(item);
        if let (Ok(got), Some(task)) = (&item.outcome, &item.loaded) {
            match check_one(&item.task, task, got) {
                Ok((verdict, problems)) => {
                    let expected = item.task.with_extension("plan.json");
                    if args.bless && verdict != Verdict::Same {
                        write_atomic(&expected, plan_json(got)?.as_bytes())?;
                        r.blessed = true;
                    }
                    r.verdict = Some(verdict);
                    r.problems = problems;
                }
                Err(e) => {
                    r.status = "error";
                    r.detail = Some(format!("{e:#}"));
                }
            }
        }
        records.push(r);
    }
    let mut s = summary(records, clock);
    let verdicts = |v: Verdict| {
        s.records
            .iter()
            .filter(|r| r.verdict.as_ref() == Some(&v) && !r.blessed)
            .count()
    };
    let (regressed, new) = (verdicts(Verdict::Regressed), verdicts(Verdict::New));
    s.regressed = Some(regressed);
    s.new = Some(new);
    let text = graspless::io::to_json(&s, true)? + "\n";
    report(&s, args.json, &text)?;
    Ok(outcome(&s, regressed + new > 0))
}

/// The planned task (file `task`, loaded as `t`) against its expected plan.
fn check_one(task: &Path, t: &Task, got: &Plan) -> Result<(Verdict, Vec<String>)> {
    let expected = task.with_extension("plan.json");
    let want = if expected.exists() {
        Some(load_plan(&expected).with_context(|| "the expected plan".to_string())?)
    } else {
        None
    };
    Ok(check_against(t, got, want.as_ref()))
}

fn plan_json(plan: &Plan) -> Result<String> {
    Ok(graspless::io::to_json(plan, true)? + "\n")
}

fn outcome(s: &Summary, negative: bool) -> Outcome {
    if s.errors > 0 {
        Outcome::BadInput
    } else if negative {
        Outcome::Negative
    } else {
        Outcome::Success
    }
}

/// The table (or the JSON) on stdout, each error and problem on stderr.
fn report(s: &Summary, json: bool, text: &str) -> Result<()> {
    let mut out = terminal::stdout();
    if json {
        out.write_all(text.as_bytes())?;
    } else {
        let checking = s.regressed.is_some();
        writeln!(
            out,
            "{:<32} {:<8} {:>9} {:>6} {:>8}  {}",
            "task",
            "status",
            "cost",
            "steps",
            "seconds",
            if checking { "verdict" } else { "plan" }
        )?;
        for r in &s.records {
            let name = stem(Path::new(&r.task));
            let last = match (&r.verdict, r.blessed) {
                (Some(v), blessed) => format!(
                    "{}{}",
                    serde_json::to_value(v)?.as_str().unwrap_or("?"),
                    if blessed { " (blessed)" } else { "" }
                ),
                (None, _) => r.plan.clone().unwrap_or_default(),
            };
            writeln!(
                out,
                "{:<32} {:<8} {:>9} {:>6} {:>8.3}  {}",
                name,
                r.status,
                r.cost.map_or("-".to_string(), |c| format!("{c:.4}")),
                r.steps,
                r.seconds,
                last
            )?;
        }
        let mut line = format!(
            "{} task{}: {} found, {} no plan, {} error{}",
            s.tasks,
            if s.tasks == 1 { "" } else { "s" },
            s.found,
            s.no_plan,
            s.errors,
            if s.errors == 1 { "" } else { "s" }
        );
        if let (Some(reg), Some(new)) = (s.regressed, s.new) {
            line += &format!(", {reg} regressed, {new} without an expected plan");
        }
        writeln!(out, "{line} ({:.1} s)", s.seconds)?;
    }
    for r in &s.records {
        let name = stem(Path::new(&r.task));
        if r.status == "error" {
            say!(
                "{name}: error: {}",
                terminal::shown(r.detail.as_deref().unwrap_or(""))
            );
        }
        for p in &r.problems {
            say!("{name}: {}", terminal::shown(p));
        }
    }
    Ok(())
}
