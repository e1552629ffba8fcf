//! Modes along one tumble (or pivot tilt) at fine angular steps.

use super::analyse::analyse_instant;
use super::script::Script;
use crate::error::{Error, Result};
use crate::modes::Mode;
use crate::numeric::tidy;
use crate::states::{Motion, Stance, tilt_up, tumble};

/// One angle of a sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepRow {
    /// Rotation angle from the start of the motion (deg).
    pub angle_deg: f64,
    /// Chosen modes (`None`: no admissible mode vector).
    pub modes: Option<Vec<Mode>>,
    /// Commanded normal forces (N).
    pub commanded_normal_forces: Option<Vec<Option<f64>>>,
    /// Stability value.
    pub stability: Option<f64>,
}

/// Sweep motion `motion` of the script (default: its first tumble or pivot) over `steps` equal
/// angular steps (`steps + 1` instants, both ends included). Returns the motion index and the rows.
pub fn sweep(
    script: &Script,
    motion: Option<usize>,
    steps: usize,
) -> Result<(usize, Vec<SweepRow>)> {
    let index = match motion {
        Some(i) if i < script.motions.len() => i,
        Some(i) => {
            return Err(Error::invalid(
                "--motion",
                format!(
                    "the script has {} motions, no motion {i}",
                    script.motions.len()
                ),
            ));
        }
        None => script
            .motions
            .iter()
            .position(|m| matches!(m, Motion::Tumble { .. } | Motion::Pivot { .. }))
            .ok_or_else(|| {
                Error::invalid("motion", "the script has no tumble or pivot to sweep")
            })?,
    };
    if steps == 0 {
        return Err(Error::invalid("--steps", "must be at least 1"));
    }
    let before = script.expand(Some(index))?;
    let mut placement = before.placement.clone();
    if matches!(placement.stance, Stance::Tilted { .. }) {
        let (_, p) = crate::states::tilt_down(&script.object, &placement, 1)?;
        placement = p;
    }
    let obj = &script.object;
    let instants = match &script.motions[index] {
        Motion::Tumble { edge, .. } => {
            let e = script.edge_index(*edge, &placement, &format!("motion[{index}]"))?;
            tumble(obj, &placement, e, steps)?.0
        }
        Motion::Pivot { edge, tilt, .. } => {
            let e = script.edge_index(*edge, &placement, &format!("motion[{index}]"))?;
            tilt_up(obj, &placement, e, *tilt, steps)?.0
        }
        _ => {
            return Err(Error::invalid(
                format!("motion[{index}]"),
                "only a tumble or a pivot can be swept",
            ));
        }
    };
    let rows = instants
        .iter()
        .map(|inst| {
            inst.check_fingers(obj, &before.fingers)?;
            let (_, d) = analyse_instant(obj, &before.fingers, inst, &script.params)?;
            let best = d.best();
            Ok(SweepRow {
                angle_deg: tidy(inst.angle.to_degrees()),
                modes: best.map(|c| c.modes.clone()),
                commanded_normal_forces: best.and_then(|c| c.forces().map(<[_]>::to_vec)),
                stability: best.and_then(|c| c.stability()),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((index, rows))
}
