//! `graspless plan` and `graspless verify`.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::Result;
use clap::Args;

use super::Outcome;
use super::terminal::{self, say};
use graspless::io::{refuse_overwrite, require_extension, write_atomic};
use graspless::plan::PlanStatus;
use graspless::planner::{Budget, SearchResult, StopReason, Task, plan, to_dot};
use graspless::verify::{load_plan, task_verification, verification};

#[derive(Debug, Args)]
pub(crate) struct PlanArgs {
    /// Task file (TOML). Several files or directories of them (`*.toml`) plan as a batch, in
    /// parallel, and need `--out-dir`.
    #[arg(required = true, value_name = "TASK")]
    tasks: Vec<PathBuf>,
    /// Write the plan (JSON) here; the step table then goes to stdout. Without it the plan goes to
    /// stdout and the table to stderr. One task only.
    #[arg(short, long, value_name = "PLAN", conflicts_with = "out_dir")]
    output: Option<PathBuf>,
    /// Write the explored contact-state graph (Graphviz DOT) here. One task only.
    #[arg(long, value_name = "FILE", conflicts_with = "out_dir")]
    dot: Option<PathBuf>,
    /// Batch: write each task's plan to `DIR/NAME.plan.json` and the batch's records to
    /// `DIR/summary.json`; a table of the tasks goes to stdout.
    #[arg(long, value_name = "DIR")]
    out_dir: Option<PathBuf>,
    /// Batch: only every N-th task, starting at the I-th (1-based), for one job of a job array.
    #[arg(long, value_name = "I/N", requires = "out_dir")]
    shard: Option<graspless::planner::Shard>,
    /// Print a JSON report on stdout instead of the table: with `-o`, the plan's status, summary
    /// (cost, no-plan reason and diagnosis) and search statistics; with `--out-dir`, the batch
    /// summary. Without either, the plan itself is the JSON on stdout.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
pub(crate) struct VerifyArgs {
    /// Plan file (JSON).
    plan: PathBuf,
    /// Also check the plan against this task file: the start (face, position, yaw), the goal
    /// (within its tolerances), the analysis settings, the finger count, the object (hull and mass
    /// properties) and the task name.
    #[arg(long, value_name = "TASK")]
    task: Option<PathBuf>,
    /// Print the verdict as JSON on stdout: `{format, plan, verified, steps, not_executing,
    /// problems: [{field, message}]}` (`not_executing`: the steps that do not execute in the
    /// execution model as verify re-runs it, or null); the problems are not repeated on stderr.
    #[arg(long)]
    json: bool,
}

/// `verify --json`'s record.
#[derive(serde::Serialize)]
struct VerifyRecord {
    format: &'static str,
    plan: String,
    verified: bool,
    steps: usize,
    /// Steps that do not execute in the execution model, re-run by `verify` (or have no admissible
    /// modes); `null` when the plan could not be run in it.
    not_executing: Option<Vec<usize>>,
    problems: Vec<graspless::verify::Problem>,
}

/// What `plan -o PLAN --json` adds to a [`Report`](super::run::Report).
#[derive(serde::Serialize)]
struct PlanSearch {
    /// Why the search stopped before proving the plan the best (a found plan), if it did.
    stopped_early: Option<String>,
    search: SearchCounts,
}

/// The search statistics of a plan run.
#[derive(serde::Serialize)]
struct SearchCounts {
    expanded: usize,
    motions_checked: usize,
    finger_sets_decided: usize,
    admitted: usize,
    rejected_by_finger_rules: usize,
    rejected_by_cuts: usize,
    rejected_by_bound: usize,
    rejected_by_mode_engine: usize,
    lp_solves: usize,
    solver_failures: usize,
}

impl SearchCounts {
    fn of(st: &graspless::planner::SearchStats) -> SearchCounts {
        let p = &st.placement;
        SearchCounts {
            expanded: st.expanded,
            motions_checked: st.checked,
            finger_sets_decided: p.sets_decided,
            admitted: p.admitted,
            rejected_by_finger_rules: p.rejected_by_rule,
            rejected_by_cuts: p.rejected_by_cut,
            rejected_by_bound: p.rejected_by_bound,
            rejected_by_mode_engine: p.rejected_by_engine,
            lp_solves: st.lp_solves,
            solver_failures: p.solver_failures,
        }
    }
}

impl std::fmt::Display for SearchCounts {
    /// The line under the step table.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} states expanded, {} motions checked, {} finger sets decided ({} admitted; rejected: {} by the finger rules, {} by cuts, {} by the all-position bound, {} by the mode engine), {} LPs",
            self.expanded,
            self.motions_checked,
            self.finger_sets_decided,
            self.admitted,
            self.rejected_by_finger_rules,
            self.rejected_by_cuts,
            self.rejected_by_bound,
            self.rejected_by_mode_engine,
            self.lp_solves
        )?;
        if self.solver_failures > 0 {
            write!(
                f,
                ", solver failures: {} (those sets were not admitted)",
                self.solver_failures
            )?;
        }
        Ok(())
    }
}

pub(crate) fn run(args: &PlanArgs) -> Result<Outcome> {
    if args.json && args.output.is_none() && args.out_dir.is_none() {
        anyhow::bail!(
            "--json: needs -o PLAN or --out-dir DIR (without them the plan itself is the JSON on stdout)"
        );
    }
    if args.shard.is_some() && args.out_dir.is_none() {
        anyhow::bail!("--shard: only with --out-dir DIR (a batch)");
    }
    if let Some(dir) = &args.out_dir {
        return super::batch::plan_many(&args.tasks, dir, args.shard, args.json);
    }
    let [task] = args.tasks.as_slice() else {
        anyhow::bail!(
            "tasks: {} task files given; a batch needs --out-dir DIR",
            args.tasks.len()
        );
    };
    if task.is_dir() {
        anyhow::bail!(
            "tasks: {} is a directory; a batch needs --out-dir DIR",
            task.display()
        );
    }
    plan_one(task, args)
}

fn plan_one(task_path: &std::path::Path, args: &PlanArgs) -> Result<Outcome> {
    // Outputs are checked before any work: the right extension, never one of the inputs.
    if let Some(o) = &args.output {
        require_extension("--output", o, &["json"])?;
        refuse_overwrite("--output", o, &[task_path])?;
    }
    if let Some(d) = &args.dot {
        require_extension("--dot", d, &["dot", "gv"])?;
        let mut inputs: Vec<&std::path::Path> = vec![task_path];
        inputs.extend(args.output.as_deref());
        refuse_overwrite("--dot", d, &inputs)?;
    }
    let task = Task::load(task_path)?;
    for w in &task.warnings {
        say!("warning: {}", terminal::shown(w));
    }
    let start = Instant::now();
    let mut last = start;
    let interactive = std::io::stderr().is_terminal();
    let mut shown = false;
    let mut progress = |expanded: usize| {
        if interactive && last.elapsed() >= Duration::from_secs(1) {
            last = Instant::now();
            shown = true;
            eprint!(
                "\rsearching: {expanded} states expanded, {:.0} s",
                start.elapsed().as_secs_f64()
            );
        }
    };
    let (plan_file, result) = plan(&task, &mut progress)?;
    if shown {
        say!();
    }
    if let Some(path) = &args.dot {
        write_atomic(path, to_dot(&task, &result).as_bytes())?;
    }
    let json = graspless::io::to_json(&plan_file, true)? + "\n";
    let mut table: Box<dyn Write> = match &args.output {
        Some(path) => {
            write_atomic(path, json.as_bytes())?;
            Box::new(terminal::stdout())
        }
        None => {
            terminal::stdout().write_all(json.as_bytes())?;
            Box::new(terminal::stderr())
        }
    };
    let st = &result.stats;
    if let (true, Some(path)) = (args.json, &args.output) {
        super::run::Report {
            format: "graspless-plan-report/1",
            task: &task.name,
            plan: path.display().to_string(),
            status: plan_file.status,
            summary: &plan_file.summary,
            search: Some(PlanSearch {
                stopped_early: match plan_file.status {
                    PlanStatus::Found => stopped_early(&result),
                    PlanStatus::NoPlan => None,
                },
                search: SearchCounts::of(st),
            }),
            steps: super::run::step_rows(&plan_file),
        }
        .print()?;
        return Ok(match plan_file.status {
            PlanStatus::Found => Outcome::Success,
            PlanStatus::NoPlan => Outcome::Negative,
        });
    }
    let counts = SearchCounts::of(st).to_string();
    if plan_file.status == PlanStatus::Found {
        super::run::write_steps(&mut table, &plan_file)?;
        if let (Some(lb), Some(cost)) = (plan_file.summary.cost_lower_bound, plan_file.summary.cost)
        {
            writeln!(table, "  optimal cost lies in [{lb:.4}, {cost:.4}]")?;
        }
        if let Some(why) = stopped_early(&result) {
            writeln!(
                table,
                "  search stopped early: {why}; the plan may not be the best"
            )?;
        }
        writeln!(table, "  {counts}")?;
        Ok(Outcome::Success)
    } else {
        match &result.stop {
            Some(s @ StopReason::Budget(b)) => {
                // Advice to raise a limit only where it can be raised.
                use graspless::planner::{MAX_EXPANSIONS, MAX_SET_CHECKS, MAX_TIME_LIMIT};
                let raisable = match b {
                    Budget::Expansions(n) => *n < MAX_EXPANSIONS,
                    Budget::SetChecks => task.max_set_checks < MAX_SET_CHECKS,
                    Budget::Time(t) => *t < MAX_TIME_LIMIT,
                    Budget::Motions(_) => false,
                };
                say!(
                    "no plan for {}: {s}; {}",
                    terminal::shown(&task.name),
                    if raisable {
                        "a larger limit may find one"
                    } else {
                        "that limit is at its largest allowed value"
                    }
                )
            }
            Some(s) => say!("no plan for {}: {s}", terminal::shown(&task.name)),
            None => say!("no plan for {}", terminal::shown(&task.name)),
        }
        if let Some(c) = &result.closest {
            say!(
                "  closest to the goal: face {} at ({:.3}, {:.3}) m, yaw {:.1} deg, {:.3} m from the goal position, {:.1} deg of tumbles from the goal face (cost to go at least {:.4})",
                c.face,
                c.position[0],
                c.position[1],
                c.yaw_deg,
                c.distance,
                c.face_change_deg,
                c.cost_to_go_bound
            );
        }
        if let Some(d) = &result.diagnosis {
            say!("  {}", d.message());
        } else if let Some(((name, r), n)) = st.most_common_rejection() {
            let times = if n == 1 {
                "once".to_string()
            } else {
                format!("{n} times")
            };
            say!(
                "  most common rejection: {name}: {} ({times})",
                r.describe()
            );
        }
        say!("  {counts}");
        Ok(Outcome::Negative)
    }
}

pub(crate) fn verify(args: &VerifyArgs) -> Result<Outcome> {
    let plan = load_plan(&args.plan)?;
    let v = match &args.task {
        Some(t) => task_verification(&plan, &Task::load(t)?),
        None => verification(&plan),
    };
    let not_executing = v.not_executing();
    let problems = v.problems;
    if args.json {
        let record = VerifyRecord {
            format: "graspless-verify/1",
            plan: args.plan.display().to_string(),
            verified: problems.is_empty(),
            steps: plan.steps.len(),
            not_executing,
            problems,
        };
        let text = graspless::io::to_json(&record, true)? + "\n";
        terminal::stdout().write_all(text.as_bytes())?;
        return Ok(if record.verified {
            Outcome::Success
        } else {
            Outcome::Negative
        });
    }
    if problems.is_empty() {
        writeln!(
            terminal::stdout(),
            "{}: {} steps verified",
            terminal::shown(args.plan.display()),
            plan.steps.len()
        )?;
        if let Some(not_executing) = not_executing.filter(|n| !n.is_empty()) {
            writeln!(
                terminal::stdout(),
                "{}: not executable in the execution model: step{} {} ({} of {}; `graspless execute` says why)",
                terminal::shown(args.plan.display()),
                if not_executing.len() == 1 { "" } else { "s" },
                ranges(&not_executing),
                not_executing.len(),
                plan.steps.len()
            )?;
        }
        Ok(Outcome::Success)
    } else {
        for p in &problems {
            say!(
                "{}: {}",
                terminal::shown(args.plan.display()),
                terminal::shown(p)
            );
        }
        let n = problems.len();
        say!(
            "{}: {n} problem{}",
            terminal::shown(args.plan.display()),
            if n == 1 { "" } else { "s" }
        );
        Ok(Outcome::Negative)
    }
}

/// Sorted step indices as ranges: `0-3, 7, 9-10`.
fn ranges(steps: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < steps.len() {
        let mut j = i;
        while j + 1 < steps.len() && steps[j + 1] == steps[j] + 1 {
            j += 1;
        }
        out.push(if i == j {
            steps[i].to_string()
        } else {
            format!("{}-{}", steps[i], steps[j])
        });
        i = j + 1;
    }
    out.join(", ")
}

/// Why a search that found a plan stopped before proving it the best: a limit of the task, or
/// the whole-lattice phase's own budget for improving the skeleton's plan (then the stated bound
/// is the least estimate left open).
fn stopped_early(result: &SearchResult) -> Option<String> {
    result.stop.as_ref().map(|s| s.to_string()).or_else(|| {
        result.improvement_stopped.then(|| {
            format!(
                "the whole lattice was searched for {} more expansions after the first plan \
                 (open states could still cost less)",
                graspless::planner::IMPROVE_EXPANSIONS
            )
        })
    })
}
