//! `graspless modes`: determine control modes for scene files.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};

use super::Outcome;
use super::terminal::{self, say};
use graspless::io::{ModesReport, load_scene};
use graspless::modes::{Analyzer, Criterion, DetermineOptions, Strategy};

#[derive(Debug, Args)]
pub(crate) struct ModesArgs {
    /// Scene files (.toml or .json).
    #[arg(required = true, value_name = "SCENE")]
    scenes: Vec<PathBuf>,
    /// Print one JSON object per scene on its own line instead of tables.
    #[arg(long)]
    json: bool,
    /// Evaluate every mode vector (no pruning).
    #[arg(long)]
    all: bool,
    /// Paper's variant: minimise the sum of commanded forces subject to stability >= Z.
    #[arg(long, value_name = "Z", allow_hyphen_values = true)]
    min_stability: Option<f64>,
    /// How the stability LP is posed (same answer; `full` is the paper's LP as written).
    #[arg(long, value_enum, default_value_t = StrategyArg::Lazy)]
    strategy: StrategyArg,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum StrategyArg {
    Lazy,
    Full,
}

pub(crate) fn run(args: &ModesArgs) -> Result<Outcome> {
    let criterion = match args.min_stability {
        None => Criterion::MaxStability,
        Some(z) if z.is_finite() && z > 0.0 => Criterion::MinForce { z_min: z },
        Some(z) => anyhow::bail!(
            "--min-stability: must be a finite number > 0 (got {z}); without it the stability is maximised"
        ),
    };
    let options = DetermineOptions {
        criterion,
        exhaustive: args.all,
        deadline: None,
    };
    let strategy = match args.strategy {
        StrategyArg::Lazy => Strategy::Lazy,
        StrategyArg::Full => Strategy::Full,
    };
    let mut out = std::io::BufWriter::new(terminal::stdout());
    let mut all_stable = true;
    let mut first_error: Option<anyhow::Error> = None;
    for path in &args.scenes {
        let name = path.display().to_string();
        let result = load_scene(path)
            .map_err(anyhow::Error::from)
            .and_then(|scene| {
                let analyzer = Analyzer::new(scene).with_strategy(strategy);
                let d = analyzer.determine(&options).with_context(|| name.clone())?;
                if let Criterion::MinForce { z_min } = criterion
                    && !d.stable()
                {
                    // Say whether the target is above what any mode vector reaches.
                    let best = analyzer
                        .determine(&DetermineOptions::default())
                        .with_context(|| name.clone())?;
                    match best.best().and_then(|c| c.stability().map(|z| (z, c))) {
                        Some((z, c)) if z < z_min => say!(
                            "{name}: the required stability {z_min} is above the largest reachable, {z:.6} (modes {})",
                            graspless::modes::mode_string(&c.modes)
                        ),
                        _ => {}
                    }
                }
                Ok(d)
            });
        let determination = match result {
            Ok(d) => d,
            Err(e) => {
                // Report every bad scene, keep going, exit 2 at the end.
                if first_error.is_some() {
                    say!("error: {}", terminal::shown(format!("{e:#}")));
                } else {
                    first_error = Some(e);
                }
                continue;
            }
        };
        all_stable &= determination.stable();
        let report = ModesReport::new(&name, &determination);
        if args.json {
            out.write_all(graspless::io::to_json(&report, false)?.as_bytes())?;
            writeln!(out)?;
        } else {
            super::table::write_report(&mut out, &report)?;
        }
    }
    out.flush()?;
    match first_error {
        Some(e) => Err(e),
        None if all_stable => Ok(Outcome::Success),
        None => Ok(Outcome::Negative),
    }
}
