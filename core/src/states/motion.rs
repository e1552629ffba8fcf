//! The one motion vocabulary of scripts and the planner: what the object does next, with the
//! instants it is analysed at, the placement it reaches and its cost.

use super::instant::{FingerPlacement, Instant, Primitive};
use super::primitives::{
    Placement, Sampling, Stance, pivot_sampled, roll_sampled, rotate_sampled, slide_sampled,
    tilt_down_sampled, tilt_up_sampled, tumble_sampled,
};
use crate::error::{Error, Result};
use crate::geometry::RigidObject;

/// A hull edge named by index, or as the edge between the support face and another face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EdgeRef {
    /// A hull edge index.
    Index(usize),
    /// The edge between the current support face (or the face a pivot stance was tilted up from)
    /// and this face.
    Towards(usize),
}

impl EdgeRef {
    /// The hull edge meant from `placement`.
    pub fn resolve(self, object: &RigidObject, placement: &Placement) -> Result<usize> {
        match self {
            EdgeRef::Index(e) if e < object.hull.edges.len() => Ok(e),
            EdgeRef::Index(e) => Err(Error::invalid("motion", format!("edge {e} does not exist"))),
            EdgeRef::Towards(f) => {
                let from = match placement.stance {
                    Stance::Resting { face } => face,
                    Stance::Tilted { from, .. } => from,
                };
                object.hull.edge_between(from, f).ok_or_else(|| {
                    Error::invalid(
                        "motion",
                        format!("face {f} does not share an edge with the support face {from}"),
                    )
                })
            }
        }
    }
}

/// One motion of the object on the table.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Translate by `distance` (m) along the horizontal world `direction`.
    Slide {
        /// Direction `[x, y]` (world; normalised when applied).
        direction: [f64; 2],
        /// Distance (m).
        distance: f64,
    },
    /// Rotate by `angle` (rad, counter-clockwise seen from above) about the vertical axis through
    /// `center` (world `[x, y]`, m; `None`: through the centre of mass).
    Rotate {
        /// Angle (rad).
        angle: f64,
        /// Axis position.
        center: Option<[f64; 2]>,
    },
    /// Tumble about a support edge onto the adjacent face, analysed at `substeps + 1` angles.
    Tumble {
        /// The edge.
        edge: EdgeRef,
        /// Sub-steps.
        substeps: usize,
    },
    /// Roll over consecutive edges: a tumble about each in turn (the first about an edge of the
    /// resting face, each next about an edge of the face the previous one reached), the whole
    /// analysed at `substeps + 1` angles of the total rolling angle (see [`roll`]). The planner
    /// rolls a finely tessellated round object (a cylinder's side) this way instead of one tumble
    /// per facet.
    Roll {
        /// The hull edges, in order.
        edges: Vec<usize>,
        /// Sub-steps of the whole roll.
        substeps: usize,
    },
    /// Pivot by `angle` (rad) about the support-edge endpoint `about` (a hull vertex) in a stance
    /// tilted by `tilt` (rad): tilting up first when resting, and lowering back onto the face after
    /// when `lower`.
    Pivot {
        /// The support edge.
        edge: EdgeRef,
        /// The sticking endpoint.
        about: usize,
        /// Rotation (rad).
        angle: f64,
        /// Stance tilt (rad).
        tilt: f64,
        /// Sub-steps of each tilt.
        substeps: usize,
        /// Lower back onto the face after the pivot.
        lower: bool,
    },
    /// Lower a pivot stance back onto its face.
    Lower {
        /// Sub-steps.
        substeps: usize,
    },
    /// Move the fingers while resting stably on a face (`None`: the planner chooses them).
    Relocate {
        /// The new finger placements.
        fingers: Option<Vec<FingerPlacement>>,
    },
    /// The final rest.
    Rest,
}

/// What a motion does from a placement.
#[derive(Debug, Clone)]
pub struct MotionOutcome {
    /// The analysed instants, in order.
    pub instants: Vec<Instant>,
    /// The placement reached.
    pub to: Placement,
    /// Motion cost: metres slid plus radians turned, rolled and tilted.
    pub cost: f64,
}

impl Motion {
    /// Short name for tables, graphs and messages.
    pub fn name(&self) -> &'static str {
        match self {
            Motion::Slide { .. } => "slide",
            Motion::Rotate { .. } => "rotate",
            Motion::Tumble { .. } => "tumble",
            Motion::Roll { .. } => "roll",
            Motion::Pivot { .. } => "pivot",
            Motion::Lower { .. } => "lower",
            Motion::Relocate { .. } => "relocate",
            Motion::Rest => "rest",
        }
    }

    /// Whether this is a relocation of the fingers.
    pub fn is_relocation(&self) -> bool {
        matches!(self, Motion::Relocate { .. })
    }

    /// The hull edge the motion turns about from `from` (tumbles, pivots, lowering a stance).
    pub fn edge(&self, object: &RigidObject, from: &Placement) -> Result<Option<usize>> {
        Ok(match self {
            Motion::Tumble { edge, .. } | Motion::Pivot { edge, .. } => {
                Some(edge.resolve(object, from)?)
            }
            Motion::Lower { .. } => match from.stance {
                Stance::Tilted { edge, .. } => Some(edge),
                Stance::Resting { .. } => None,
            },
            _ => None,
        })
    }

    /// A description in words: the primitive and its parameters.
    pub fn describe(&self, object: &RigidObject, from: &Placement) -> String {
        let edge = |e: &EdgeRef| match e.resolve(object, from) {
            Ok(i) => {
                let e = &object.hull.edges[i];
                format!("edge {}-{}", e.vertices[0], e.vertices[1])
            }
            Err(_) => "an edge".into(),
        };
        match self {
            Motion::Slide {
                direction,
                distance,
            } => format!(
                "slide {distance:.3} m towards {:.0} deg",
                direction[1].atan2(direction[0]).to_degrees()
            ),
            Motion::Rotate { angle, .. } => format!("rotate {:.1} deg", angle.to_degrees()),
            Motion::Tumble { edge: e, .. } => {
                let roll = e
                    .resolve(object, from)
                    .map_or(0.0, |i| object.hull.edges[i].rolling_angle);
                format!("tumble about {} by {:.1} deg", edge(e), roll.to_degrees())
            }
            Motion::Roll { edges, .. } => format!(
                "roll over {} edges by {:.1} deg",
                edges.len(),
                object.hull.rolled_angle(edges).to_degrees()
            ),
            Motion::Pivot {
                edge: e,
                about,
                angle,
                ..
            } => format!(
                "pivot on {} about vertex {about} by {:.1} deg",
                edge(e),
                angle.to_degrees()
            ),
            Motion::Lower { .. } => "lower the pivot stance".into(),
            Motion::Relocate { .. } => "relocate the fingers".into(),
            Motion::Rest => "rest".into(),
        }
    }

    /// The instants of this motion from `from`, the placement it reaches and its cost.
    pub fn apply(&self, object: &RigidObject, from: &Placement) -> Result<MotionOutcome> {
        self.apply_sampled(object, from, Sampling::Instants)
    }

    /// [`Motion::apply`], or with [`Sampling::EndOnly`] the same without the instants (left
    /// empty): the same checks, placement reached and cost, for searches that need only those.
    pub(crate) fn apply_sampled(
        &self,
        object: &RigidObject,
        from: &Placement,
        sampling: Sampling,
    ) -> Result<MotionOutcome> {
        let done = |(instants, to): (Vec<Instant>, Placement), cost: f64| MotionOutcome {
            instants,
            to,
            cost,
        };
        Ok(match self {
            Motion::Slide {
                direction,
                distance,
            } => done(
                slide_sampled(object, from, *direction, *distance, sampling)?,
                *distance,
            ),
            Motion::Rotate { angle, center } => {
                let c = center.unwrap_or_else(|| {
                    let t = from.pose.translation.vector;
                    [t.x, t.y]
                });
                done(rotate_sampled(object, from, *angle, c, sampling)?, angle.abs())
            }
            Motion::Tumble { edge, substeps } => {
                let e = edge.resolve(object, from)?;
                done(
                    tumble_sampled(object, from, e, *substeps, sampling)?,
                    object.hull.edges[e].rolling_angle,
                )
            }
            Motion::Roll { edges, substeps } => done(
                roll_sampled(object, from, edges, *substeps, sampling)?,
                object.hull.rolled_angle(edges),
            ),
            Motion::Pivot {
                edge,
                about,
                angle,
                tilt,
                substeps,
                lower,
            } => {
                let e = edge.resolve(object, from)?;
                let mut instants = Vec::new();
                let mut cost = angle.abs();
                let mut at = from.clone();
                match from.stance {
                    Stance::Resting { .. } => {
                        let (up, p) = tilt_up_sampled(object, from, e, *tilt, *substeps, sampling)?;
                        instants.extend(up);
                        cost += tilt;
                        at = p;
                    }
                    Stance::Tilted { edge: current, .. } if current != e => {
                        return Err(Error::invalid(
                            "motion",
                            "a pivot on another edge needs the stance lowered first",
                        ));
                    }
                    Stance::Tilted { .. } => {}
                }
                let (pi, mut at) = pivot_sampled(object, &at, *about, *angle, sampling)?;
                instants.extend(pi);
                if *lower {
                    let stance_tilt = tilt_of(&at);
                    let (down, p) = tilt_down_sampled(object, &at, *substeps, sampling)?;
                    instants.extend(down);
                    cost += stance_tilt;
                    at = p;
                }
                MotionOutcome {
                    instants,
                    to: at,
                    cost,
                }
            }
            Motion::Lower { substeps } => done(
                tilt_down_sampled(object, from, *substeps, sampling)?,
                tilt_of(from),
            ),
            Motion::Relocate { .. } => {
                let face = from.face("relocate")?;
                if !object.hull.faces[face].is_stable() {
                    return Err(Error::invalid(
                        "motion",
                        format!(
                            "relocation needs a stable rest, but face {face} is not stable without fingers"
                        ),
                    ));
                }
                done(
                    (
                        vec![from.at_rest(object, Primitive::Relocate)?],
                        from.clone(),
                    ),
                    0.0,
                )
            }
            Motion::Rest => done(
                (vec![from.at_rest(object, Primitive::Rest)?], from.clone()),
                0.0,
            ),
        })
        .map(|mut outcome| {
            // A rest's or relocation's one instant is checked like the others, not kept.
            if sampling == Sampling::EndOnly {
                outcome.instants.clear();
            }
            outcome
        })
    }
}

/// The tilt (rad) of a pivot stance, 0 when resting.
fn tilt_of(p: &Placement) -> f64 {
    match p.stance {
        Stance::Tilted { tilt, .. } => tilt,
        Stance::Resting { .. } => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{MassProperties, MassSpec, prism_mesh};

    /// Without its instants a motion reaches the same placement at the same cost, and fails where
    /// it fails (every primitive, from a rest and from a pivot stance, on a hexagonal prism).
    #[test]
    fn the_end_alone_is_the_end_of_the_instants() {
        let mesh = prism_mesh(0.05, 0.2, 6);
        let mass = MassProperties::of_mesh(&mesh, MassSpec::Mass(1.0)).unwrap();
        let object = RigidObject::new(&mesh, mass).unwrap();
        let hull = &object.hull;
        let rest = Placement::resting(&object, 0, 0.3, [0.1, -0.2]);
        let mut motions = vec![
            Motion::Slide {
                direction: [0.6, 0.8],
                distance: 0.3,
            },
            Motion::Slide {
                direction: [0.0, 0.0],
                distance: 0.3,
            },
            Motion::Rotate {
                angle: -0.7,
                center: Some([0.2, 0.0]),
            },
            Motion::Lower { substeps: 3 },
            Motion::Rest,
        ];
        for e in 0..hull.edges.len() {
            motions.push(Motion::Tumble {
                edge: EdgeRef::Index(e),
                substeps: 4,
            });
            motions.push(Motion::Roll {
                edges: vec![e],
                substeps: 4,
            });
            for about in hull.edges[e].vertices {
                motions.push(Motion::Pivot {
                    edge: EdgeRef::Index(e),
                    about,
                    angle: 0.4,
                    tilt: 0.05,
                    substeps: 3,
                    lower: e % 2 == 0,
                });
            }
        }
        let e0 = hull
            .edges
            .iter()
            .position(|e| e.faces.contains(&0))
            .unwrap();
        let tilted = Motion::Pivot {
            edge: EdgeRef::Index(e0),
            about: hull.edges[e0].vertices[0],
            angle: 0.2,
            tilt: 0.05,
            substeps: 2,
            lower: false,
        }
        .apply(&object, &rest)
        .unwrap()
        .to;
        let (mut ok, mut failed) = (0, 0);
        for from in [&rest, &tilted] {
            for m in &motions {
                let full = m.apply(&object, from);
                let end = m.apply_sampled(&object, from, Sampling::EndOnly);
                match (full, end) {
                    (Ok(a), Ok(b)) => {
                        assert!(b.instants.is_empty());
                        assert!(!a.instants.is_empty(), "{m:?}");
                        assert_eq!((a.to, a.cost), (b.to, b.cost), "{m:?}");
                        ok += 1;
                    }
                    (Err(a), Err(b)) => {
                        assert_eq!(a.to_string(), b.to_string());
                        failed += 1;
                    }
                    (a, b) => panic!("{m:?}: {a:?} against {b:?}"),
                }
            }
        }
        assert!(ok > 20 && failed > 20, "{ok} ended, {failed} failed");
    }
}
