//! Human-readable tables.

use std::io::Write;

use graspless::io::ModesReport;
use graspless::modes::{Mode, Status};

fn modes_text(modes: &[Mode]) -> String {
    graspless::modes::mode_string(modes)
}

pub(crate) use graspless::numeric::human as number;

fn forces_text(forces: &[Option<f64>]) -> String {
    forces
        .iter()
        .map(|f| f.map_or("-".to_string(), number))
        .collect::<Vec<_>>()
        .join(" ")
}

fn status_text(s: Status) -> &'static str {
    match s {
        Status::Evaluated => "evaluated",
        Status::Pruned => "pruned",
        Status::ExcessiveInternalForce => "excessive internal force",
        Status::Infeasible => "infeasible",
    }
}

/// Write the table of one scene: every mode vector, its status, stability and commanded forces, the
/// chosen one marked with `*`.
pub(crate) fn write_report(out: &mut impl Write, r: &ModesReport) -> std::io::Result<()> {
    writeln!(out, "{}", super::terminal::shown(&r.scene))?;
    let n = r.combinations.first().map_or(1, |c| c.modes.len());
    let mw = (2 * n - 1).max(5);
    writeln!(
        out,
        "    {:<mw$}  {:<24}  {:>9}  commanded normal forces (N)",
        "modes", "status", "stability"
    )?;
    let best = r.best.as_ref().map(|b| &b.modes);
    for c in &r.combinations {
        let mark = if Some(&c.modes) == best { "*" } else { " " };
        let z = c.stability.map_or("-".to_string(), number);
        let f = c
            .commanded_normal_forces
            .as_deref()
            .map_or("-".to_string(), forces_text);
        writeln!(
            out,
            "  {mark} {:<mw$}  {:<24}  {:>9}  {}",
            modes_text(&c.modes),
            status_text(c.status),
            z,
            f
        )?;
    }
    match &r.best {
        Some(b) => writeln!(
            out,
            "  best: {}  stability {}  forces {}  ({})",
            modes_text(&b.modes),
            number(b.stability),
            forces_text(&b.forces),
            if r.stable { "stable" } else { "not stable" }
        )?,
        None => writeln!(out, "  best: none (no admissible mode vector; not stable)")?,
    }
    writeln!(out, "  LP solves: {}", r.lp_solves)?;
    writeln!(out)
}
