//! `graspless run` and `graspless sweep`: scripted motions.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;

use super::Outcome;
use super::table::number;
use super::terminal::{self, say};
use graspless::modes::mode_string;
use graspless::plan::{
    ExecutionRecord, Plan, PlanStatus, Script, SweepRow, analyse, sweep as sweep_script,
};

#[derive(Debug, Args)]
pub(crate) struct RunArgs {
    /// Script file (TOML).
    script: PathBuf,
    /// Write the plan (JSON) here; the step table then goes to stdout. Without it the plan goes to
    /// stdout and the table to stderr.
    #[arg(short, long, value_name = "PLAN")]
    output: Option<PathBuf>,
    /// With `-o`: print a JSON report on stdout instead of the table (`{format, task, plan,
    /// status, summary, steps}`, the steps as the table's rows).
    #[arg(long, requires = "output")]
    json: bool,
}

/// `run -o PLAN --json`'s and `plan -o PLAN --json`'s report (docs/design.md section 5).
#[derive(serde::Serialize)]
pub(crate) struct Report<'a, S: serde::Serialize> {
    pub(crate) format: &'static str,
    pub(crate) task: &'a str,
    /// The plan file written.
    pub(crate) plan: String,
    pub(crate) status: PlanStatus,
    pub(crate) summary: &'a graspless::plan::Summary,
    /// The planner's: why a found plan's search stopped early (or null) and its statistics.
    #[serde(flatten)]
    pub(crate) search: Option<S>,
    /// The step table's rows.
    pub(crate) steps: Vec<StepRow>,
}

impl<S: serde::Serialize> Report<'_, S> {
    /// Print on stdout.
    pub(crate) fn print(&self) -> Result<()> {
        let text = graspless::io::to_json(self, true)? + "\n";
        terminal::stdout().write_all(text.as_bytes())?;
        Ok(())
    }
}

#[derive(Debug, Args)]
pub(crate) struct SweepArgs {
    /// Script file (TOML); the first tumble or pivot is swept unless --motion says otherwise.
    script: PathBuf,
    /// Index of the motion to sweep (from 0).
    #[arg(long)]
    motion: Option<usize>,
    /// Number of equal angular steps (the sweep has steps + 1 rows), 1 to 10000.
    #[arg(long, default_value_t = 90, value_parser = clap::value_parser!(u16).range(1..=10000))]
    steps: u16,
    /// Write the rows as CSV here.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write an SVG chart of stability against angle, with the mode vectors as coloured bands.
    #[arg(long, value_name = "FILE")]
    svg: Option<PathBuf>,
    /// Print JSON lines instead of the table.
    #[arg(long)]
    json: bool,
}

fn load(path: &Path) -> Result<Script> {
    let (script, warnings) = Script::load(path)?;
    for w in warnings {
        say!("warning: {}", terminal::shown(w));
    }
    Ok(script)
}

fn forces_text(f: &Option<Vec<Option<f64>>>) -> String {
    f.as_ref().map_or("-".into(), |v| {
        v.iter()
            .map(|x| x.map_or("-".to_string(), number))
            .collect::<Vec<_>>()
            .join(" ")
    })
}

/// One row of the step table, as `--json` reports print it.
#[derive(serde::Serialize)]
pub(crate) struct StepRow {
    index: usize,
    primitive: &'static str,
    /// `face`, `edge` or `vertex`.
    support: String,
    /// Per finger `position` / `force`; null when no vector is admissible.
    modes: Option<Vec<graspless::modes::Mode>>,
    stability: Option<f64>,
    mode_switches: usize,
    /// The execution model's verdict (null: no record, or no admissible modes).
    executes: Option<bool>,
    /// N per force finger, null per position finger.
    commanded_normal_forces: Option<Vec<Option<f64>>>,
    /// The motion as the table words it (`0 tumble edge 2-3, 90.0 deg (1/4)`).
    motion: String,
}

/// The step table's rows.
pub(crate) fn step_rows(plan: &Plan) -> Vec<StepRow> {
    plan.steps
        .iter()
        .map(|s| {
            let m = &s.motion;
            let angle = if m.angle_deg != 0.0 {
                format!(", at {:.1} deg", m.angle_deg)
            } else {
                String::new()
            };
            // A rest has no parameters: no space before the empty summary.
            let what = match m.params.summary() {
                p if p.is_empty() => m.params.name().to_string(),
                p => format!("{} {p}", m.params.name()),
            };
            StepRow {
                index: s.index,
                primitive: s.primitive.name(),
                support: format!("{:?}", s.support.kind).to_lowercase(),
                modes: s.modes.clone(),
                stability: s.stability,
                mode_switches: s.mode_switches,
                executes: s.execution.as_ref().and_then(|x| x.executes),
                commanded_normal_forces: s.commanded_normal_forces.clone(),
                motion: format!(
                    "{} {what}{angle} ({}/{})",
                    m.index,
                    m.instant + 1,
                    m.instants
                ),
            }
        })
        .collect()
}

/// One line per step: primitive, modes, forces, stability.
pub(crate) fn write_steps(out: &mut dyn Write, plan: &Plan) -> std::io::Result<()> {
    writeln!(
        out,
        "{}: {} steps",
        terminal::shown(&plan.task),
        plan.steps.len()
    )?;
    writeln!(
        out,
        "  {:>4}  {:<9} {:<8} {:<11} {:>9}  {:>8}  {:<8}  {:<16} motion",
        "step", "primitive", "support", "modes", "stability", "switches", "executes", "forces (N)"
    )?;
    for (r, s) in step_rows(plan).into_iter().zip(&plan.steps) {
        let modes = r.modes.as_deref().map_or("none".to_string(), mode_string);
        let z = r.stability.map_or("-".to_string(), number);
        writeln!(
            out,
            "  {:>4}  {:<9} {:<8} {:<11} {:>9}  {:>8}  {:<8}  {:<16} {}",
            r.index,
            r.primitive,
            r.support,
            modes,
            z,
            r.mode_switches,
            ExecutionRecord::verdict(s.execution.as_ref()),
            forces_text(&r.commanded_normal_forces),
            r.motion.replace("  ", " ")
        )?;
    }
    write_summary(out, plan)
}

/// The summary lines under the step table: the totals, and how many steps execute in the model.
fn write_summary(out: &mut dyn Write, plan: &Plan) -> std::io::Result<()> {
    let m = &plan.summary;
    writeln!(
        out,
        "  cost {}, mode switches {}, relocations {}, min stability {}, LP solves {}: {}",
        m.cost.map_or("-".to_string(), |c| format!("{c:.3}")),
        m.mode_switches,
        m.relocations,
        m.min_stability.map_or("none".to_string(), number),
        m.lp_solves,
        if plan.status == PlanStatus::Found {
            "every step stable"
        } else {
            "NOT every step reaches the required stability"
        }
    )?;
    let records: Vec<&ExecutionRecord> = plan
        .steps
        .iter()
        .filter_map(|s| s.execution.as_ref())
        .collect();
    let rechosen: Vec<String> = plan
        .steps
        .iter()
        .filter(|s| s.modes_rechosen)
        .map(|s| s.index.to_string())
        .collect();
    if !rechosen.is_empty() {
        writeln!(
            out,
            "  modes re-chosen to execute at step{} {} (the assignment's do not execute there)",
            if rechosen.len() == 1 { "" } else { "s" },
            if rechosen.len() <= 8 {
                rechosen.join(", ")
            } else {
                format!(
                    "{}, ... ({} steps)",
                    rechosen[..8].join(", "),
                    rechosen.len()
                )
            }
        )?;
    }
    if !records.is_empty() {
        let executing = records.iter().filter(|x| x.executes == Some(true)).count();
        if executing == records.len()
            && let Some(r) = plan.summary.execution_rounds
        {
            writeln!(
                out,
                "  searched {r} more time{}, refusing the finger sets of motions that did not \
                 execute",
                if r == 1 { "" } else { "s" }
            )?;
        }
        writeln!(
            out,
            "  execution model: {executing} of {} steps execute{}",
            records.len(),
            if executing == records.len() {
                String::new()
            } else if let Some(k) = plan.summary.modes_choice_stopped_at {
                format!(
                    "; the time limit (planner.time_limit_s) stopped re-choosing modes at step \
                     {k}, later steps keep their assigned ones (`graspless execute PLAN` says why \
                     they do not execute)"
                )
            } else if plan.status == PlanStatus::Found && plan.analysis.executable_modes {
                match plan.summary.execution_rounds {
                    Some(r) => format!(
                        "; neither re-choosing the modes of the others nor {r} more search{} \
                         refusing their finger sets made them execute (`graspless execute PLAN` \
                         says why)",
                        if r == 1 { "" } else { "es" }
                    ),
                    None => "; re-choosing the modes of the others did not make them execute \
                             (`graspless execute PLAN` says why)"
                        .to_string(),
                }
            } else if plan.status == PlanStatus::Found {
                "; modes not chosen to execute (`executable_modes = false`); `graspless execute \
                 PLAN` says why the others do not"
                    .to_string()
            } else {
                "; each step's `execution.problems` in the plan file say why the others do not"
                    .to_string()
            }
        )?;
    }
    Ok(())
}

pub(crate) fn run(args: &RunArgs) -> Result<Outcome> {
    if let Some(o) = &args.output {
        graspless::io::require_extension("--output", o, &["json"])?;
        graspless::io::refuse_overwrite("--output", o, &[&args.script])?;
    }
    let script = load(&args.script)?;
    let expansion = script
        .expand(None)
        .with_context(|| args.script.display().to_string())?;
    let plan = analyse(&script, &expansion)?;
    let json = graspless::io::to_json(&plan, true)?;
    match &args.output {
        Some(path) => {
            graspless::io::write_atomic(path, (json + "\n").as_bytes())?;
            if args.json {
                Report::<()> {
                    format: "graspless-run-report/1",
                    task: &plan.task,
                    plan: path.display().to_string(),
                    status: plan.status,
                    summary: &plan.summary,
                    search: None,
                    steps: step_rows(&plan),
                }
                .print()?;
            } else {
                write_steps(&mut terminal::stdout(), &plan)?;
            }
        }
        None => {
            let mut out = terminal::stdout();
            writeln!(out, "{json}")?;
            write_steps(&mut terminal::stderr(), &plan)?;
        }
    }
    Ok(if plan.status == PlanStatus::Found {
        Outcome::Success
    } else {
        Outcome::Negative
    })
}

fn csv_text(rows: &[SweepRow]) -> String {
    let fingers = rows
        .iter()
        .find_map(|r| r.modes.as_ref().map(Vec::len))
        .unwrap_or(0);
    let mut s = String::from("angle_deg,modes,stability");
    for i in 0..fingers {
        s.push_str(&format!(",force_{i}"));
    }
    s.push('\n');
    for r in rows {
        let modes = r
            .modes
            .as_deref()
            .map_or("none".to_string(), |m| mode_string(m).replace(' ', ""));
        let z = r.stability.map_or(String::new(), |z| z.to_string());
        s.push_str(&format!("{},{modes},{z}", r.angle_deg));
        for i in 0..fingers {
            let f = r
                .commanded_normal_forces
                .as_ref()
                .and_then(|f| f.get(i).copied().flatten());
            s.push_str(&format!(",{}", f.map_or(String::new(), |f| f.to_string())));
        }
        s.push('\n');
    }
    s
}

pub(crate) fn sweep(args: &SweepArgs) -> Result<Outcome> {
    for (field, path, ext) in [("--csv", &args.csv, "csv"), ("--svg", &args.svg, "svg")] {
        if let Some(p) = path {
            graspless::io::require_extension(field, p, &[ext])?;
            graspless::io::refuse_overwrite(field, p, &[&args.script])?;
        }
    }
    let script = load(&args.script)?;
    let (index, rows) = sweep_script(&script, args.motion, usize::from(args.steps))
        .with_context(|| args.script.display().to_string())?;
    let mut out = std::io::BufWriter::new(terminal::stdout());
    if args.json {
        for r in &rows {
            out.write_all(graspless::io::to_json(r, false)?.as_bytes())?;
            writeln!(out)?;
        }
    } else {
        writeln!(
            out,
            "{}: motion {index}, {} angles",
            terminal::shown(args.script.display()),
            rows.len()
        )?;
        writeln!(
            out,
            "  {:>9}  {:<11} {:>9}  forces (N)",
            "angle deg", "modes", "stability"
        )?;
        for r in &rows {
            let modes = r.modes.as_deref().map_or("none".to_string(), mode_string);
            let z = r.stability.map_or("-".to_string(), number);
            writeln!(
                out,
                "  {:>9.3}  {:<11} {:>9}  {}",
                r.angle_deg,
                modes,
                z,
                forces_text(&r.commanded_normal_forces)
            )?;
        }
    }
    out.flush()?;
    if let Some(path) = &args.csv {
        graspless::io::write_atomic(path, csv_text(&rows).as_bytes())?;
    }
    if let Some(path) = &args.svg {
        super::chart::write_sweep_svg(
            path,
            &format!("{} (motion {index})", script.name),
            &rows,
            script.min_stability,
        )
        .with_context(|| format!("{}: cannot write the chart", path.display()))?;
    }
    let all_stable = rows.iter().all(|r| {
        r.stability
            .is_some_and(|z| graspless::modes::meets_stability(z, script.min_stability))
    });
    Ok(if all_stable {
        Outcome::Success
    } else {
        Outcome::Negative
    })
}
