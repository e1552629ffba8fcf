//! The motion a plan step belongs to, as written in the plan file: the primitive with its
//! parameters, the instant's place in it, and the way back to a [`Motion`] for `verify`.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::geometry::RigidObject;
use crate::numeric::{clean, clean3};
use crate::states::{EdgeRef, FingerPlacement, Instant, Motion, Placement};

/// A motion's primitive and parameters (world frame for directions and centres, hull vertex indices
/// of the plan's `object` for edges and vertices, degrees for angles).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "primitive", rename_all = "lowercase", deny_unknown_fields)]
pub enum MotionParams {
    /// Translate on the table.
    Slide {
        /// Unit direction `[x, y]` (world).
        direction: [f64; 2],
        /// Distance (m).
        distance: f64,
    },
    /// Rotate about a vertical axis.
    Rotate {
        /// Angle (deg), counter-clockwise seen from above.
        angle_deg: f64,
        /// The axis on the table `[x, y]` (m, world).
        center: [f64; 2],
    },
    /// Tumble about a support edge onto the next face.
    Tumble {
        /// The edge's endpoints (hull vertices).
        edge: [usize; 2],
        /// Rolling angle of the whole tumble (deg).
        total_deg: f64,
        /// Sub-steps (the motion has `substeps + 1` instants).
        substeps: usize,
    },
    /// Roll over consecutive edges, a tumble about each in turn, analysed at `substeps + 1` angles
    /// of the whole roll.
    Roll {
        /// Each edge's endpoints (hull vertices), in order.
        edges: Vec<[usize; 2]>,
        /// Rolling angle of the whole roll (deg).
        total_deg: f64,
        /// Sub-steps (the motion has `substeps + 1` instants).
        substeps: usize,
    },
    /// Pivot about one endpoint of a support edge, tilting up first when resting and lowering after
    /// when `lower`.
    Pivot {
        /// The support edge's endpoints.
        edge: [usize; 2],
        /// The sticking endpoint.
        about: usize,
        /// Rotation about the vertical through `about` (deg).
        angle_deg: f64,
        /// Stance tilt (deg).
        tilt_deg: f64,
        /// Sub-steps of each tilt.
        substeps: usize,
        /// Whether the motion lowers the stance at its end.
        lower: bool,
    },
    /// Lower a pivot stance onto its face.
    Lower {
        /// The support edge's endpoints.
        edge: [usize; 2],
        /// Sub-steps.
        substeps: usize,
    },
    /// Move the fingers (object-frame points, m).
    Relocate {
        /// The points before.
        from: Vec<[f64; 3]>,
        /// The points after.
        to: Vec<[f64; 3]>,
    },
    /// The final rest.
    Rest,
}

/// The motion of one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionRecord {
    /// Which motion of the plan (from 0; the steps of one motion are consecutive).
    pub index: usize,
    /// This instant's place in the motion, `0..instants`.
    pub instant: usize,
    /// Instants of the motion.
    pub instants: usize,
    /// Rolling or tilt angle at this instant (deg; 0 for other motions).
    pub angle_deg: f64,
    /// The primitive and its parameters.
    pub params: MotionParams,
}

fn points(f: &[FingerPlacement]) -> Vec<[f64; 3]> {
    f.iter().map(|f| clean3(&f.point)).collect()
}

impl MotionParams {
    /// The record of `motion` applied from `from`; `before`/`after`: the fingers around it.
    pub fn of(
        motion: &Motion,
        object: &RigidObject,
        from: &Placement,
        before: &[FingerPlacement],
        after: &[FingerPlacement],
    ) -> Result<MotionParams> {
        let edge = || -> Result<[usize; 2]> {
            let e = motion.edge(object, from)?.unwrap_or(0);
            Ok(object.hull.edges[e].vertices)
        };
        Ok(match motion {
            Motion::Slide {
                direction,
                distance,
            } => {
                let n = (direction[0].hypot(direction[1])).max(f64::MIN_POSITIVE);
                MotionParams::Slide {
                    direction: [clean(direction[0] / n), clean(direction[1] / n)],
                    distance: clean(*distance),
                }
            }
            Motion::Rotate { angle, center } => {
                let t = from.pose.translation.vector;
                let c = center.unwrap_or([t.x, t.y]);
                MotionParams::Rotate {
                    angle_deg: clean(angle.to_degrees()),
                    center: [clean(c[0]), clean(c[1])],
                }
            }
            Motion::Tumble { substeps, .. } => {
                let e = motion.edge(object, from)?.unwrap_or(0);
                MotionParams::Tumble {
                    edge: object.hull.edges[e].vertices,
                    total_deg: clean(object.hull.edges[e].rolling_angle.to_degrees()),
                    substeps: *substeps,
                }
            }
            Motion::Roll { edges, substeps } => MotionParams::Roll {
                edges: edges
                    .iter()
                    .map(|&e| object.hull.edges[e].vertices)
                    .collect(),
                total_deg: clean(object.hull.rolled_angle(edges).to_degrees()),
                substeps: *substeps,
            },
            Motion::Pivot {
                about,
                angle,
                tilt,
                substeps,
                lower,
                ..
            } => MotionParams::Pivot {
                edge: edge()?,
                about: *about,
                angle_deg: clean(angle.to_degrees()),
                tilt_deg: clean(tilt.to_degrees()),
                substeps: *substeps,
                lower: *lower,
            },
            Motion::Lower { substeps } => MotionParams::Lower {
                edge: edge()?,
                substeps: *substeps,
            },
            Motion::Relocate { .. } => MotionParams::Relocate {
                from: points(before),
                to: points(after),
            },
            Motion::Rest => MotionParams::Rest,
        })
    }

    /// The motion these parameters describe, for `object` (`None`: an edge or vertex that is not
    /// the object's).
    pub fn motion(&self, object: &RigidObject) -> Option<Motion> {
        let edge = |e: &[usize; 2]| {
            object
                .hull
                .edge_with_vertices(e[0], e[1])
                .map(EdgeRef::Index)
        };
        Some(match self {
            MotionParams::Slide {
                direction,
                distance,
            } => Motion::Slide {
                direction: *direction,
                distance: *distance,
            },
            MotionParams::Rotate { angle_deg, center } => Motion::Rotate {
                angle: angle_deg.to_radians(),
                center: Some(*center),
            },
            MotionParams::Tumble {
                edge: e, substeps, ..
            } => Motion::Tumble {
                edge: edge(e)?,
                substeps: *substeps,
            },
            MotionParams::Roll {
                edges, substeps, ..
            } => Motion::Roll {
                edges: edges
                    .iter()
                    .map(|e| object.hull.edge_with_vertices(e[0], e[1]))
                    .collect::<Option<Vec<usize>>>()?,
                substeps: *substeps,
            },
            MotionParams::Pivot {
                edge: e,
                about,
                angle_deg,
                tilt_deg,
                substeps,
                lower,
            } => Motion::Pivot {
                edge: edge(e)?,
                about: *about,
                angle: angle_deg.to_radians(),
                tilt: tilt_deg.to_radians(),
                substeps: *substeps,
                lower: *lower,
            },
            MotionParams::Lower { substeps, .. } => Motion::Lower {
                substeps: *substeps,
            },
            MotionParams::Relocate { .. } => Motion::Relocate { fingers: None },
            MotionParams::Rest => Motion::Rest,
        })
    }

    /// The primitive's name, as its `primitive` tag in the file.
    pub fn name(&self) -> &'static str {
        match self {
            MotionParams::Slide { .. } => "slide",
            MotionParams::Rotate { .. } => "rotate",
            MotionParams::Tumble { .. } => "tumble",
            MotionParams::Roll { .. } => "roll",
            MotionParams::Pivot { .. } => "pivot",
            MotionParams::Lower { .. } => "lower",
            MotionParams::Relocate { .. } => "relocate",
            MotionParams::Rest => "rest",
        }
    }

    /// Short description for the step table: the primitive's parameters.
    pub fn summary(&self) -> String {
        match self {
            MotionParams::Slide {
                direction,
                distance,
            } => format!(
                "{distance:.3} m at {:.0} deg",
                direction[1].atan2(direction[0]).to_degrees()
            ),
            MotionParams::Rotate { angle_deg, .. } => format!("{angle_deg:+.1} deg"),
            MotionParams::Tumble {
                edge, total_deg, ..
            } => format!("edge {}-{}, {total_deg:.1} deg", edge[0], edge[1]),
            MotionParams::Roll {
                edges, total_deg, ..
            } => format!("{} edges, {total_deg:.1} deg", edges.len()),
            MotionParams::Pivot {
                edge,
                about,
                angle_deg,
                tilt_deg,
                ..
            } => format!(
                "edge {}-{} about {about}, {angle_deg:+.1} deg at tilt {tilt_deg:.1}",
                edge[0], edge[1]
            ),
            MotionParams::Lower { edge, .. } => format!("edge {}-{}", edge[0], edge[1]),
            MotionParams::Relocate { to, .. } => format!("{} fingers", to.len()),
            MotionParams::Rest => String::new(),
        }
    }
}

/// The records of the instants of one motion.
pub fn motion_records(
    index: usize,
    params: &MotionParams,
    instants: &[Instant],
) -> Vec<MotionRecord> {
    instants
        .iter()
        .enumerate()
        .map(|(k, i)| MotionRecord {
            index,
            instant: k,
            instants: instants.len(),
            angle_deg: clean(i.angle.to_degrees()),
            params: params.clone(),
        })
        .collect()
}
