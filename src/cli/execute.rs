//! `graspless execute`: a plan's steps in the compliant execution model.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use graspless::execution::{Limits, Stiffness};
use graspless::plan::{ContactKind, ExecutionRecord};
use graspless::verify::{load_plan, verification};

use super::Outcome;
use super::terminal::{self, say};

#[derive(Debug, Args)]
pub(crate) struct ExecuteArgs {
    /// Plan file (JSON).
    plan: PathBuf,
    /// Print the checks as JSON (one object: the plan's name, the stiffnesses, the limits, one
    /// record per step; for a plan that does not verify: `verified: false` and its problems).
    #[arg(long)]
    json: bool,
}

/// The JSON `graspless execute --json` prints.
#[derive(serde::Serialize)]
struct Report<'a> {
    plan: &'a str,
    stiffness: &'a Stiffness,
    limits: &'a Limits,
    executes: bool,
    steps: Vec<StepOut<'a>>,
}

/// What `--json` prints for a plan that does not verify (so it is not executed).
#[derive(serde::Serialize)]
struct Unverified<'a> {
    plan: &'a str,
    verified: bool,
    executes: bool,
    /// `verify`'s problems, one line each.
    problems: &'a [String],
}

/// One step of the report: its index and its execution record.
#[derive(serde::Serialize)]
struct StepOut<'a> {
    step: usize,
    #[serde(flatten)]
    record: &'a ExecutionRecord,
}

pub(crate) fn run(args: &ExecuteArgs) -> Result<Outcome> {
    let plan = load_plan(&args.plan)?;
    // Only a plan that verifies is executed: the model takes its poses, modes and forces as given.
    // `verify` runs the model on it (the plan's stiffnesses and limits): its records are
    // the report.
    let v = verification(&plan);
    let problems: Vec<String> = v.problems.iter().map(ToString::to_string).collect();
    if !problems.is_empty() {
        for p in &problems {
            say!(
                "{}: {}",
                terminal::shown(args.plan.display()),
                terminal::shown(p)
            );
        }
        say!(
            "{}: does not verify ({} problem{}), so it is not executed",
            terminal::shown(args.plan.display()),
            problems.len(),
            if problems.len() == 1 { "" } else { "s" }
        );
        if args.json {
            let report = Unverified {
                plan: &plan.task,
                verified: false,
                executes: false,
                problems: &problems,
            };
            writeln!(
                terminal::stdout(),
                "{}",
                graspless::io::to_json(&report, false)?
            )?;
        }
        return Ok(Outcome::Negative);
    }
    let stiffness = plan.analysis.stiffness;
    let limits = plan.analysis.execution_limits;
    let Some(checks) = v.execution else {
        anyhow::bail!(
            "{}: the execution model could not be run",
            args.plan.display()
        );
    };
    let executes = checks.iter().all(|c| c.executes == Some(true));
    let mut out = terminal::stdout();
    if args.json {
        let report = Report {
            plan: &plan.task,
            stiffness: &stiffness,
            limits: &limits,
            executes,
            steps: checks
                .iter()
                .enumerate()
                .map(|(step, record)| StepOut { step, record })
                .collect(),
        };
        writeln!(out, "{}", graspless::io::to_json(&report, false)?)?;
    } else {
        writeln!(
            out,
            "{}: {} steps in the execution model",
            terminal::shown(&plan.task),
            checks.len()
        )?;
        writeln!(
            out,
            "  step  executes  stick use  finger forces (N)        deviation       problems"
        )?;
        for (c, s) in checks.iter().zip(&plan.steps) {
            let fingers: Vec<String> = c
                .forces
                .iter()
                .filter(|f| f.kind == ContactKind::Finger)
                .map(|f| graspless::numeric::human(f.normal))
                .collect();
            let verdict = ExecutionRecord::verdict(Some(c));
            let stick = c.stick_use.map_or("-".to_string(), |u| {
                if u < 100.0 {
                    format!("{u:.2}")
                } else {
                    format!("{u:.1e}")
                }
            });
            let deviation = match (c.deviation_m, c.deviation_deg) {
                (Some(m), Some(d)) => format!("{:.3} mm {d:.2}°", 1e3 * m),
                _ => "-".to_string(),
            };
            writeln!(
                out,
                "  {:>4}  {:<8}  {:>9}  {:<23}  {:>15}  {}",
                s.index,
                verdict,
                stick,
                fingers.join(" "),
                deviation,
                terminal::shown(
                    c.problems
                        .iter()
                        .cloned()
                        .chain(c.warnings.iter().map(|w| format!("(warning) {w}")))
                        .collect::<Vec<_>>()
                        .join("; ")
                )
            )?;
        }
        let failing = checks.iter().filter(|c| c.executes != Some(true)).count();
        writeln!(
            out,
            "  {}",
            if failing == 0 {
                "every step executes in the model".to_string()
            } else {
                format!(
                    "{failing} of {} steps do not execute in the model",
                    checks.len()
                )
            }
        )?;
    }
    Ok(if executes {
        Outcome::Success
    } else {
        Outcome::Negative
    })
}
