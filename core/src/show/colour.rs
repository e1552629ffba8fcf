//! The colours of modes, one scheme for every picture the tool draws (viewer, storyboard, sweep
//! charts).
//!
//! A finger is drawn in [`POSITION`] or [`FORCE`] colour. A whole mode vector (the modes of all
//! fingers of an instant) gets a colour that depends on the vector alone, never on the order in which
//! vectors appear in a chart: vectors are numbered `2^n - 1 + sum_i [mode_i = force] 2^i` for `n`
//! fingers (so `P` is 1, `F` 2, `P P` 3, `F P` 4, ...), and number `k` takes the hue
//! `k * 137.508 deg` (the golden angle, which keeps neighbouring numbers far apart on the colour
//! wheel). "No admissible mode vector" is [`NONE`] grey.

use crate::modes::Mode;

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// Position-controlled fingers (blue).
pub const POSITION: Rgb = Rgb(31, 119, 180);
/// Force-controlled fingers and their force arrows (red-orange).
pub const FORCE: Rgb = Rgb(230, 85, 13);
/// No admissible mode vector (grey).
pub const NONE: Rgb = Rgb(170, 170, 170);
/// Support contacts that stick (green).
pub const STICKING: Rgb = Rgb(44, 160, 44);
/// Support contacts that slide, and their sliding direction (pink).
pub const SLIDING: Rgb = Rgb(227, 119, 194);
/// The motion: its direction arrow, turning edge and pivot vertex (purple).
pub const MOTION: Rgb = Rgb(148, 103, 189);
/// Failing instants and the required stability line (red).
pub const FAIL: Rgb = Rgb(200, 20, 20);
/// Instants that do not execute in the execution model (brown: the plan is stable, the model
/// doubts it; apart from the red of failing instants and the orange of force fingers).
pub const NOT_EXECUTING: Rgb = Rgb(150, 75, 0);

/// The colour of one finger's mode.
pub fn mode_colour(mode: Mode) -> Rgb {
    match mode {
        Mode::Position => POSITION,
        Mode::Force => FORCE,
    }
}

/// The number of a mode vector in the scheme of the module docs (`None`: more than 24 fingers).
fn vector_number(modes: &[Mode]) -> Option<u64> {
    let n = u32::try_from(modes.len()).ok().filter(|&n| n <= 24)?;
    let code: u64 = modes
        .iter()
        .enumerate()
        .filter(|(_, m)| **m == Mode::Force)
        .map(|(i, _)| 1u64 << i)
        .sum();
    Some((1u64 << n) - 1 + code)
}

/// The colour of a whole mode vector (`None`: no admissible vector), the same in every chart.
pub fn vector_colour(modes: Option<&[Mode]>) -> Rgb {
    let Some(k) = modes.and_then(vector_number) else {
        return NONE;
    };
    let hue = (k as f64 * 137.507_764).rem_euclid(360.0);
    hsl(hue, 0.62, 0.55)
}

/// HSL (hue in degrees, saturation and lightness in [0, 1]) to sRGB.
fn hsl(h: f64, s: f64, l: f64) -> Rgb {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let hp = h / 60.0;
    let x = c * (1.0 - (hp.rem_euclid(2.0) - 1.0).abs());
    let (r, g, b) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let byte = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    Rgb(byte(r), byte(g), byte(b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use Mode::{Force as F, Position as P};

    #[test]
    fn vectors_are_numbered_by_length_then_force_bits() {
        assert_eq!(vector_number(&[P]), Some(1));
        assert_eq!(vector_number(&[F]), Some(2));
        assert_eq!(vector_number(&[P, P]), Some(3));
        assert_eq!(vector_number(&[F, P]), Some(4));
        assert_eq!(vector_number(&[P, F]), Some(5));
        assert_eq!(vector_number(&[F, F]), Some(6));
        assert_eq!(vector_number(&[P, P, P]), Some(7));
    }

    #[test]
    fn colours_are_distinct_for_small_vectors_and_none_is_grey() {
        let mut seen = vec![vector_colour(None)];
        for n in 1..=4usize {
            for code in 0..(1u32 << n) {
                let v: Vec<Mode> = (0..n)
                    .map(|i| if code >> i & 1 == 1 { F } else { P })
                    .collect();
                let c = vector_colour(Some(&v));
                assert!(!seen.contains(&c), "{v:?} repeats a colour");
                seen.push(c);
            }
        }
        assert_eq!(vector_colour(None), NONE);
        assert_eq!(hsl(0.0, 1.0, 0.5), Rgb(255, 0, 0));
        assert_eq!(hsl(120.0, 1.0, 0.5), Rgb(0, 255, 0));
        assert_eq!(Rgb(1, 2, 255).hex(), "#0102ff");
    }
}
