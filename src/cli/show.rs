//! `graspless show`: a plan as an interactive 3D viewer (HTML) or a storyboard (SVG).

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use clap::{Args, ValueEnum};

use graspless::show::{View, html, storyboard};
use graspless::verify::load_plan;

use super::Outcome;
use super::terminal::say;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    /// One self-contained HTML page: 3D view, step slider, stability chart, table of steps.
    Html,
    /// A storyboard: one panel per motion, printable.
    Svg,
}

#[derive(Debug, Args)]
pub(crate) struct ShowArgs {
    /// Plan file (JSON, as `plan` and `run` write it).
    plan: PathBuf,
    /// Output file; its extension (`.html`, `.svg`) chooses the picture unless `--format` is given.
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
    /// Picture to write (default: from the output file's extension).
    #[arg(long, value_enum)]
    format: Option<Format>,
}

fn format_of(args: &ShowArgs) -> Result<Format> {
    let ext = args
        .output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let by_extension = match ext.as_deref() {
        Some("html" | "htm") => Some(Format::Html),
        Some("svg") => Some(Format::Svg),
        _ => None,
    };
    match (args.format, by_extension) {
        (Some(f), Some(e)) if f != e => bail!(
            "{}: the extension says {} but --format says {}",
            args.output.display(),
            name(e),
            name(f)
        ),
        (Some(f), _) | (None, Some(f)) => Ok(f),
        (None, None) => bail!(
            "{}: cannot tell the picture from the extension (use .html or .svg, or --format)",
            args.output.display()
        ),
    }
}

/// The format's name as `--format` spells it.
fn name(f: Format) -> String {
    f.to_possible_value()
        .map_or_else(String::new, |v| v.get_name().to_string())
}

fn write(path: &Path, text: &str) -> Result<()> {
    Ok(graspless::io::write_atomic(path, text.as_bytes())?)
}

pub(crate) fn run(args: &ShowArgs) -> Result<Outcome> {
    let format = format_of(args)?;
    graspless::io::refuse_overwrite("--output", &args.output, &[&args.plan])?;
    let plan = load_plan(&args.plan)?;
    let view = View::of(&plan).map_err(|e| e.in_file(&args.plan))?;
    let text = match format {
        Format::Html => html(&view),
        Format::Svg => storyboard(&view),
    };
    write(&args.output, &text)?;
    // The steps each kind of mark is on, as the picture shows them.
    let marked = |pick: &dyn Fn(&graspless::show::ViewStep) -> bool, verb: [&str; 2]| {
        let steps: Vec<String> = view
            .steps
            .iter()
            .filter(|s| pick(s))
            .map(|s| s.index.to_string())
            .collect();
        match steps.len() {
            0 => String::new(),
            1 => format!("; step {} {} (marked)", steps[0], verb[0]),
            n if n <= 4 => format!("; steps {} {} (marked)", steps.join(", "), verb[1]),
            n => format!(
                "; {n} steps {} (marked; the first {})",
                verb[1],
                steps[..3].join(", ")
            ),
        }
    };
    let failing = marked(&|s| !s.meets, ["fails", "fail"]);
    let not_executing = marked(
        &|s| s.executes == Some(false),
        ["does not execute", "do not execute"],
    );
    say!(
        "{}: {} steps drawn ({:.0} KB){failing}{not_executing}",
        super::terminal::shown(args.output.display()),
        view.steps.len(),
        text.len() as f64 / 1024.0
    );
    Ok(Outcome::Success)
}
