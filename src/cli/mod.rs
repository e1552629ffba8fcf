//! Command-line front end: argument parsing, exit codes, output routing.
//!
//! Exit codes: 0 success, 1 "not stable" / "no plan", 2 error (one line on stderr, never a
//! backtrace). JSON goes to stdout; progress and diagnostics to stderr.

mod batch;
mod chart;
mod execute;
mod inspect;
mod modes;
mod plan;
mod run;
mod show;
mod table;
mod terminal;

use std::io::Write;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use terminal::say;

/// Exit codes of the tool as a whole (`graspless --help`); each subcommand's `--help` lists its own.
const EXIT_CODES: &str = "Exit codes: 0 success (stable, plan found, verified), 1 not stable / no plan / \
                          verification failed, 2 bad input or error (one line on stderr). Each \
                          subcommand's --help gives its own.";
const MODES_EXIT_CODES: &str = "Exit codes: 0 every scene has a stable best vector, 1 some scene \
                                has none (not stable, no equilibrium, or --min-stability not met), 2 \
                                bad input (one line on stderr; the other scenes are still reported).";
const INSPECT_EXIT_CODES: &str =
    "Exit codes: 0 the model was read, 2 bad input (one line on stderr).";
const RUN_EXIT_CODES: &str = "Exit codes: 0 every step has an admissible mode vector, 1 some step \
                              has none (the plan is still written, status no_plan), 2 bad input (one \
                              line on stderr).";
const PLAN_EXIT_CODES: &str = "Exit codes: 0 a plan was found (batch: for every task), 1 no plan \
                               (infeasible or a budget; batch: for some task), 2 bad input (one line \
                               on stderr; batch: each bad task named, the others still planned).";
const VERIFY_EXIT_CODES: &str = "Exit codes: 0 every check holds, 1 a problem was found (one line \
                                 each, naming the step and the field), 2 the file cannot be read or \
                                 its structure is broken (one line naming the file and the field).";
const SWEEP_EXIT_CODES: &str = "Exit codes: 0 every angle meets min_stability, 1 some angle does \
                                not (the rows are still written), 2 bad input (one line on stderr).";
const SHOW_EXIT_CODES: &str = "Exit codes: 0 the picture was written, 2 bad input or a plan that \
                               cannot be drawn (one line on stderr).";
/// `check`'s own exit codes.
const CHECK_EXIT_CODES: &str = "Exit codes: 0 every task plans as expected (or --bless wrote the new \
                                plans), 1 a plan differs or a task has no expected plan, 2 bad input \
                                (each bad task on stderr; the others are still checked).";
/// `execute`'s own exit codes.
const EXECUTE_EXIT_CODES: &str = "Exit codes: 0 every step executes in the model, 1 a step does \
                                  not (or the plan does not verify), 2 bad input or error (one line \
                                  on stderr).";

/// Finger control modes and plans for graspless manipulation.
#[derive(Debug, Parser)]
#[command(name = "graspless", version, about, long_about = None, after_help = EXIT_CODES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Determine finger control modes for contact scenes (TOML or JSON; schema in the README).
    #[command(after_help = MODES_EXIT_CODES)]
    Modes(modes::ModesArgs),
    /// Show a model's mass properties, hull faces (with rest stability), edges and vertices.
    #[command(after_help = INSPECT_EXIT_CODES)]
    Inspect(inspect::InspectArgs),
    /// Analyse a scripted motion (TOML) step by step and write the plan.
    #[command(after_help = RUN_EXIT_CODES)]
    Run(run::RunArgs),
    /// Plan slides, tumbles and pivots from a start to a goal placement (task file, TOML).
    #[command(after_help = PLAN_EXIT_CODES)]
    Plan(plan::PlanArgs),
    /// Re-plan every task that has an expected plan beside it (`NAME.plan.json`) and compare.
    #[command(after_help = CHECK_EXIT_CODES)]
    Check(batch::CheckArgs),
    /// Re-check every step of a plan file (geometry, consistency, modes, summary).
    #[command(after_help = VERIFY_EXIT_CODES)]
    Verify(plan::VerifyArgs),
    /// Modes along one tumble or pivot tilt at fine angular steps (table, CSV, SVG chart).
    #[command(after_help = SWEEP_EXIT_CODES)]
    Sweep(run::SweepArgs),
    /// Draw a plan: an interactive 3D viewer (`-o plan.html`) or a storyboard (`-o plan.svg`).
    #[command(after_help = SHOW_EXIT_CODES)]
    Show(show::ShowArgs),
    /// Execute a plan in the compliant model (stiff fingers and table, Coulomb friction): the
    /// forces each step really gets, and whether it executes (exit 1 when a step does not).
    #[command(after_help = EXECUTE_EXIT_CODES)]
    Execute(execute::ExecuteArgs),
}

/// What a command reports besides errors.
pub(crate) enum Outcome {
    /// Everything asked for holds (exit 0).
    Success,
    /// The answer is "not stable" / "no plan" (exit 1).
    Negative,
    /// Some inputs of a batch were bad (each reported on stderr; the others were done): exit 2.
    BadInput,
}

/// Parse the command line, run, and map the outcome to an exit code.
pub fn run() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout (exit 0, or 2 when they cannot be written, e.g. to a
            // full device); usage errors, which may quote an argument, to stderr (exit 2). Both
            // through `Visible`, as plain text.
            let text = e.render().to_string();
            if e.use_stderr() {
                // One line: clap's usage and tip lines joined.
                let line: Vec<&str> = text
                    .lines()
                    .map(str::trim)
                    .filter(|l| !l.is_empty())
                    .collect();
                say!("{}", terminal::shown(line.join(" ")));
                return ExitCode::from(2);
            }
            let mut out = terminal::stdout();
            return match write!(out, "{text}").and_then(|()| out.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(err) => {
                    say!("error: cannot write to standard output: {err}");
                    ExitCode::from(2)
                }
            };
        }
    };
    let result = match cli.command {
        Command::Modes(args) => modes::run(&args),
        Command::Inspect(args) => inspect::run(&args),
        Command::Run(args) => run::run(&args),
        Command::Sweep(args) => run::sweep(&args),
        Command::Plan(args) => plan::run(&args),
        Command::Verify(args) => plan::verify(&args),
        Command::Check(args) => batch::check(&args),
        Command::Show(args) => show::run(&args),
        Command::Execute(args) => execute::run(&args),
    };
    match result {
        Ok(Outcome::Success) => ExitCode::SUCCESS,
        Ok(Outcome::Negative) => ExitCode::from(1),
        Ok(Outcome::BadInput) => ExitCode::from(2),
        // A reader that stops reading (`graspless ... | head`) is not an error.
        Err(e)
            if e.chain().any(|c| {
                c.downcast_ref::<std::io::Error>()
                    .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            }) =>
        {
            ExitCode::SUCCESS
        }
        Err(e) => {
            say!("error: {}", terminal::shown(format!("{e:#}")));
            ExitCode::from(2)
        }
    }
}
