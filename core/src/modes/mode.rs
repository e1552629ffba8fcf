//! Finger control modes and mode vectors.

use serde::{Deserialize, Serialize};

/// How one robot finger is controlled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Position-controlled: passively applies any force in its friction cone up to its normal-force limit.
    Position,
    /// Force-controlled (hybrid): actively applies the commanded normal force, any tangential force
    /// within its friction cone passively.
    Force,
}

impl Mode {
    /// One-letter tag used in tables: `P` or `F`.
    pub fn letter(self) -> char {
        match self {
            Mode::Position => 'P',
            Mode::Force => 'F',
        }
    }
}

/// Mode vectors of `n` fingers in enumeration order: by increasing number of force fingers, then
/// lexicographically with position < force, finger 0 first (for two fingers: PP, PF, FP, FF).
pub fn enumerate_mode_vectors(n: usize) -> Vec<Vec<Mode>> {
    let mut all: Vec<Vec<Mode>> = (0..1u32 << n)
        .map(|bits| {
            (0..n)
                .map(|i| {
                    if bits & (1 << (n - 1 - i)) != 0 {
                        Mode::Force
                    } else {
                        Mode::Position
                    }
                })
                .collect()
        })
        .collect();
    all.sort_by_key(|v| (v.iter().filter(|m| **m == Mode::Force).count(), v.clone()));
    all
}

/// `P F`-style text of a mode vector.
pub fn mode_string(modes: &[Mode]) -> String {
    modes
        .iter()
        .map(|m| m.letter().to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_of_two_and_three_fingers() {
        let two: Vec<String> = enumerate_mode_vectors(2)
            .iter()
            .map(|v| mode_string(v))
            .collect();
        assert_eq!(two, ["P P", "P F", "F P", "F F"]);
        let three: Vec<String> = enumerate_mode_vectors(3)
            .iter()
            .map(|v| mode_string(v))
            .collect();
        assert_eq!(
            three,
            [
                "P P P", "P P F", "P F P", "F P P", "P F F", "F P F", "F F P", "F F F"
            ]
        );
    }
}
