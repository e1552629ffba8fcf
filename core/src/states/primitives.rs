//! Contact states and the primitives between them (`docs/design.md` section 3). Every function returns the
//! analysed instants of the motion (each at the start of its sub-motion) and the placement reached.

use nalgebra::{Isometry3, Unit, Vector3};

use super::instant::{Instant, Primitive, SupportKind};
use super::pose::{face_rest_pose, rotate_about, to_world};
use crate::error::{Error, Result};
use crate::geometry::RigidObject;

/// How the object stands on the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stance {
    /// Resting on a face.
    Resting {
        /// Hull face index.
        face: usize,
    },
    /// Tilted by `tilt` (rad) about a support edge of face `from`, ready to pivot.
    Tilted {
        /// Hull edge index.
        edge: usize,
        /// The face it was tilted up from.
        from: usize,
        /// Tilt angle (rad).
        tilt: f64,
    },
}

/// Pose plus stance.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    /// Object frame to world.
    pub pose: Isometry3<f64>,
    /// Contact state.
    pub stance: Stance,
}

fn err(message: impl Into<String>) -> Error {
    Error::invalid("motion", message)
}

/// Whether a primitive builds its analysed instants or only finds where it ends: the same checks
/// and the same end placement either way (a search that needs only the end states and costs, as
/// the planner's finger-free bound, skips the instants' poses and contact lists).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// Every analysed instant.
    Instants,
    /// No instant: the end placement only.
    EndOnly,
}

impl Sampling {
    /// The analysed angles `total k / n`, `k = 0..=n` (none when only the end is wanted).
    fn angles(self, total: f64, n: usize) -> Vec<f64> {
        match self {
            Sampling::Instants => (0..=n).map(|k| total * k as f64 / n as f64).collect(),
            Sampling::EndOnly => Vec::new(),
        }
    }

    /// The one instant of a single-instant primitive (none when only the end is wanted).
    fn one(self, instant: impl FnOnce() -> Instant) -> Vec<Instant> {
        match self {
            Sampling::Instants => vec![instant()],
            Sampling::EndOnly => Vec::new(),
        }
    }
}

impl Placement {
    /// Resting on `face`, yaw `yaw` (rad), centre of mass above `xy` (m).
    pub fn resting(object: &RigidObject, face: usize, yaw: f64, xy: [f64; 2]) -> Placement {
        Placement {
            pose: face_rest_pose(&object.hull, face, yaw, xy),
            stance: Stance::Resting { face },
        }
    }

    /// The resting face, or an error naming what the primitive needs.
    pub fn face(&self, what: &str) -> Result<usize> {
        match self.stance {
            Stance::Resting { face } => Ok(face),
            Stance::Tilted { .. } => Err(err(format!("{what} needs the object resting on a face"))),
        }
    }

    /// The instant "resting on the face, everything sticking".
    pub fn at_rest(&self, object: &RigidObject, primitive: Primitive) -> Result<Instant> {
        let face = self.face("a rest step")?;
        let support = object.hull.faces[face].support.clone();
        Ok(Instant {
            primitive,
            pose: self.pose,
            support_kind: SupportKind::Face,
            velocities: vec![Vector3::zeros(); support.len()],
            support,
            angle: 0.0,
            swept: Vec::new(),
        })
    }
}

/// World velocities of `vertices` for a unit-rate turn about the vertical axis through `center`, in
/// the sense of `angle` (counter-clockwise seen from above when positive).
fn turning_velocities(
    object: &RigidObject,
    pose: &Isometry3<f64>,
    vertices: &[usize],
    center: &Vector3<f64>,
    angle: f64,
) -> Vec<Vector3<f64>> {
    let w = Vector3::z() * angle.signum();
    vertices
        .iter()
        .map(|&v| {
            let mut r = to_world(pose, &object.hull.vertices[v]) - center;
            r.z = 0.0;
            w.cross(&r)
        })
        .collect()
}

/// Slide `distance` (m) along the horizontal unit `direction`: one instant (the mechanics is the same
/// all along a straight slide), every support vertex sliding with the object's velocity.
pub fn slide(
    object: &RigidObject,
    from: &Placement,
    direction: [f64; 2],
    distance: f64,
) -> Result<(Vec<Instant>, Placement)> {
    slide_sampled(object, from, direction, distance, Sampling::Instants)
}

pub(crate) fn slide_sampled(
    object: &RigidObject,
    from: &Placement,
    direction: [f64; 2],
    distance: f64,
    sampling: Sampling,
) -> Result<(Vec<Instant>, Placement)> {
    let face = from.face("slide")?;
    let d = Vector3::new(direction[0], direction[1], 0.0);
    let d = d
        .try_normalize(1e-12)
        .ok_or_else(|| err("slide direction must be non-zero"))?;
    let instants = sampling.one(|| {
        let support = object.hull.faces[face].support.clone();
        Instant {
            primitive: Primitive::Slide,
            pose: from.pose,
            support_kind: SupportKind::Face,
            velocities: vec![d; support.len()],
            support,
            angle: 0.0,
            swept: Vec::new(),
        }
    });
    let mut to = from.clone();
    to.pose.translation.vector += d * distance;
    Ok((instants, to))
}

/// Rotate by `angle` (rad, counter-clockwise seen from above) about the vertical axis through the
/// table point `center` (m): one instant, each support vertex sliding with its own velocity.
pub fn rotate(
    object: &RigidObject,
    from: &Placement,
    angle: f64,
    center: [f64; 2],
) -> Result<(Vec<Instant>, Placement)> {
    rotate_sampled(object, from, angle, center, Sampling::Instants)
}

pub(crate) fn rotate_sampled(
    object: &RigidObject,
    from: &Placement,
    angle: f64,
    center: [f64; 2],
    sampling: Sampling,
) -> Result<(Vec<Instant>, Placement)> {
    let face = from.face("rotate")?;
    let c = Vector3::new(center[0], center[1], 0.0);
    let instants = sampling.one(|| {
        let support = object.hull.faces[face].support.clone();
        let velocities = turning_velocities(object, &from.pose, &support, &c, angle);
        Instant {
            primitive: Primitive::Rotate,
            pose: from.pose,
            support_kind: SupportKind::Face,
            velocities,
            support,
            angle: 0.0,
            swept: Vec::new(),
        }
    });
    let to = Placement {
        pose: rotate_about(&from.pose, &c, &Vector3::z_axis(), angle),
        stance: from.stance,
    };
    Ok((instants, to))
}

/// World axis (through endpoint `a`) and signed angle that roll the object about support edge `edge`
/// away from face `from` towards the edge's other face.
fn roll_axis(
    object: &RigidObject,
    pose: &Isometry3<f64>,
    edge: usize,
    from: usize,
) -> Result<(Vector3<f64>, Unit<Vector3<f64>>, usize)> {
    let e = &object.hull.edges[edge];
    if !e.faces.contains(&from) {
        return Err(err(format!(
            "edge {} ({}-{}) is not an edge of the support face {from}",
            edge, e.vertices[0], e.vertices[1]
        )));
    }
    let to = if e.faces[0] == from {
        e.faces[1]
    } else {
        e.faces[0]
    };
    let pa = to_world(pose, &object.hull.vertices[e.vertices[0]]);
    let pb = to_world(pose, &object.hull.vertices[e.vertices[1]]);
    let axis = Unit::new_normalize(pb - pa);
    // Orient the axis so that a positive rotation brings face `to` down.
    let n_to = pose.rotation * object.hull.faces[to].normal;
    Ok((pa, downward(axis, e.rolling_angle, &n_to), to))
}

/// `axis` or its opposite: the one whose rotation by `angle` turns the (world) normal `n` closer to
/// straight down. Compared, not thresholded: with a rolling angle of a fraction of a degree (a
/// finely tessellated cylinder) both signs end within any fixed tolerance of down.
fn downward(axis: Unit<Vector3<f64>>, angle: f64, n: &Vector3<f64>) -> Unit<Vector3<f64>> {
    let z = |a: &Unit<Vector3<f64>>| (nalgebra::UnitQuaternion::from_axis_angle(a, angle) * n).z;
    let flipped = -axis;
    if z(&axis) <= z(&flipped) {
        axis
    } else {
        flipped
    }
}

fn edge_instants(
    object: &RigidObject,
    pose: &Isometry3<f64>,
    edge: usize,
    pivot_point: &Vector3<f64>,
    axis: &Unit<Vector3<f64>>,
    angles: &[f64],
) -> Vec<Instant> {
    let e = &object.hull.edges[edge];
    angles
        .iter()
        .map(|&th| Instant {
            primitive: Primitive::Tumble,
            pose: rotate_about(pose, pivot_point, axis, th),
            support_kind: SupportKind::Edge,
            support: e.vertices.to_vec(),
            velocities: vec![Vector3::zeros(); 2],
            angle: th,
            swept: Vec::new(),
        })
        .collect()
}

/// Tumble about support edge `edge` from the resting face onto the adjacent face, analysed at
/// `th_k = phi k / substeps`, `k = 0..substeps`, with only the two edge endpoints in contact, sticking.
pub fn tumble(
    object: &RigidObject,
    from: &Placement,
    edge: usize,
    substeps: usize,
) -> Result<(Vec<Instant>, Placement)> {
    tumble_sampled(object, from, edge, substeps, Sampling::Instants)
}

pub(crate) fn tumble_sampled(
    object: &RigidObject,
    from: &Placement,
    edge: usize,
    substeps: usize,
    sampling: Sampling,
) -> Result<(Vec<Instant>, Placement)> {
    let face = from.face("tumble")?;
    if substeps == 0 {
        return Err(err("tumble needs at least 1 sub-step"));
    }
    let (pa, axis, to_face) = roll_axis(object, &from.pose, edge, face)?;
    let phi = object.hull.edges[edge].rolling_angle;
    let angles = sampling.angles(phi, substeps);
    let instants = edge_instants(object, &from.pose, edge, &pa, &axis, &angles);
    let mut pose = rotate_about(&from.pose, &pa, &axis, phi);
    pose.translation.vector.z = object.hull.faces[to_face].height;
    Ok((
        instants,
        Placement {
            pose,
            stance: Stance::Resting { face: to_face },
        },
    ))
}

/// One tumble of a roll: the pose it starts from, its axis (through `pivot_point`), its edge and
/// angle, and the face it leaves.
struct Leg {
    pose: Isometry3<f64>,
    pivot_point: Vector3<f64>,
    axis: Unit<Vector3<f64>>,
    edge: usize,
    angle: f64,
    from: usize,
}

/// Roll over `edges` in turn: each a tumble from the face the previous one reached (the first from
/// the resting face), the whole analysed at `substeps + 1` angles `th_k = Phi k / substeps` of the
/// total rolling angle `Phi` (not at every tumble's own sub-steps: on a finely tessellated
/// cylinder the tumbles are fractions of a degree). At each analysed angle the object is tilted on
/// the edge of the tumble under way, its two endpoints sticking; every face laid on the table
/// between two analysed angles is recorded in the later instant's `swept`, so that no finger can
/// sit on it.
pub fn roll(
    object: &RigidObject,
    from: &Placement,
    edges: &[usize],
    substeps: usize,
) -> Result<(Vec<Instant>, Placement)> {
    roll_sampled(object, from, edges, substeps, Sampling::Instants)
}

pub(crate) fn roll_sampled(
    object: &RigidObject,
    from: &Placement,
    edges: &[usize],
    substeps: usize,
    sampling: Sampling,
) -> Result<(Vec<Instant>, Placement)> {
    if edges.is_empty() {
        return Err(err("a roll needs at least one edge"));
    }
    if substeps == 0 {
        return Err(err("a roll needs at least 1 sub-step"));
    }
    let mut legs: Vec<Leg> = Vec::with_capacity(edges.len());
    let mut at = from.clone();
    for &edge in edges {
        let face = at.face("a roll")?;
        if edge >= object.hull.edges.len() {
            return Err(err(format!("edge {edge} does not exist")));
        }
        let (pivot_point, axis, to_face) = roll_axis(object, &at.pose, edge, face)?;
        let angle = object.hull.edges[edge].rolling_angle;
        let mut pose = rotate_about(&at.pose, &pivot_point, &axis, angle);
        pose.translation.vector.z = object.hull.faces[to_face].height;
        legs.push(Leg {
            pose: at.pose,
            pivot_point,
            axis,
            edge,
            angle,
            from: face,
        });
        at = Placement {
            pose,
            stance: Stance::Resting { face: to_face },
        };
    }
    let starts: Vec<f64> = legs
        .iter()
        .scan(0.0, |sum, l| {
            let s = *sum;
            *sum += l.angle;
            Some(s)
        })
        .collect();
    let total: f64 = legs.iter().map(|l| l.angle).sum();
    let last_face = at.face("a roll")?;
    if sampling == Sampling::EndOnly {
        return Ok((Vec::new(), at));
    }
    let mut instants = Vec::with_capacity(substeps + 1);
    let (mut leg, mut before) = (0usize, 0.0f64);
    for k in 0..=substeps {
        let th = total * k as f64 / substeps as f64;
        while leg + 1 < legs.len() && starts[leg + 1] <= th {
            leg += 1;
        }
        let l = &legs[leg];
        let local = (th - starts[leg]).clamp(0.0, l.angle);
        let mut i =
            edge_instants(object, &l.pose, l.edge, &l.pivot_point, &l.axis, &[local]).remove(0);
        i.angle = th;
        if k > 0 {
            i.swept = legs
                .iter()
                .zip(&starts)
                .filter(|&(_, &s)| s > before && s <= th)
                .map(|(l, _)| l.from)
                .collect();
            if k == substeps {
                i.swept.push(last_face);
            }
        }
        before = th;
        instants.push(i);
    }
    Ok((instants, at))
}

/// Tilt up about support edge `edge` by `tilt` (rad) into the pivot stance, analysed at
/// `tilt k / substeps`, `k = 0..substeps`.
pub fn tilt_up(
    object: &RigidObject,
    from: &Placement,
    edge: usize,
    tilt: f64,
    substeps: usize,
) -> Result<(Vec<Instant>, Placement)> {
    tilt_up_sampled(object, from, edge, tilt, substeps, Sampling::Instants)
}

pub(crate) fn tilt_up_sampled(
    object: &RigidObject,
    from: &Placement,
    edge: usize,
    tilt: f64,
    substeps: usize,
    sampling: Sampling,
) -> Result<(Vec<Instant>, Placement)> {
    let face = from.face("a pivot")?;
    let (pa, axis, _) = roll_axis(object, &from.pose, edge, face)?;
    let phi = object.hull.edges[edge].rolling_angle;
    if !(tilt > 0.0 && tilt < phi) {
        return Err(err(format!(
            "pivot tilt {:.3} deg must be between 0 and the edge's rolling angle {:.3} deg",
            tilt.to_degrees(),
            phi.to_degrees()
        )));
    }
    let angles = sampling.angles(tilt, substeps.max(1));
    let instants = edge_instants(object, &from.pose, edge, &pa, &axis, &angles);
    let pose = rotate_about(&from.pose, &pa, &axis, tilt);
    Ok((
        instants,
        Placement {
            pose,
            stance: Stance::Tilted {
                edge,
                from: face,
                tilt,
            },
        },
    ))
}

/// Lower a pivot stance back onto its face, analysed at `tilt (1 - k / substeps)`, `k = 0..substeps`.
pub fn tilt_down(
    object: &RigidObject,
    from: &Placement,
    substeps: usize,
) -> Result<(Vec<Instant>, Placement)> {
    tilt_down_sampled(object, from, substeps, Sampling::Instants)
}

pub(crate) fn tilt_down_sampled(
    object: &RigidObject,
    from: &Placement,
    substeps: usize,
    sampling: Sampling,
) -> Result<(Vec<Instant>, Placement)> {
    let Stance::Tilted {
        edge,
        from: face,
        tilt,
    } = from.stance
    else {
        return Err(err("not in a pivot stance"));
    };
    let e = &object.hull.edges[edge];
    let pa = to_world(&from.pose, &object.hull.vertices[e.vertices[0]]);
    let pb = to_world(&from.pose, &object.hull.vertices[e.vertices[1]]);
    let axis = Unit::new_normalize(pb - pa);
    // Rotating back: the axis sign that brings face `face` down.
    let n_face = from.pose.rotation * object.hull.faces[face].normal;
    let axis = downward(axis, tilt, &n_face);
    let n = substeps.max(1);
    let angles = sampling.angles(tilt, n);
    let mut instants = edge_instants(object, &from.pose, edge, &pa, &axis, &angles);
    for (i, k) in instants.iter_mut().zip(0..) {
        i.angle = tilt * (1.0 - k as f64 / n as f64);
    }
    let mut pose = rotate_about(&from.pose, &pa, &axis, tilt);
    pose.translation.vector.z = object.hull.faces[face].height;
    Ok((
        instants,
        Placement {
            pose,
            stance: Stance::Resting { face },
        },
    ))
}

/// In a pivot stance, rotate by `angle` (rad, counter-clockwise seen from above) about the vertical
/// axis through the support-edge endpoint `about` (a hull vertex): it sticks, the other endpoint
/// slides along its arc. One instant.
pub fn pivot(
    object: &RigidObject,
    from: &Placement,
    about: usize,
    angle: f64,
) -> Result<(Vec<Instant>, Placement)> {
    pivot_sampled(object, from, about, angle, Sampling::Instants)
}

pub(crate) fn pivot_sampled(
    object: &RigidObject,
    from: &Placement,
    about: usize,
    angle: f64,
    sampling: Sampling,
) -> Result<(Vec<Instant>, Placement)> {
    let Stance::Tilted { edge, .. } = from.stance else {
        return Err(err("pivot needs a pivot stance"));
    };
    let e = &object.hull.edges[edge];
    if !e.vertices.contains(&about) {
        return Err(err(format!(
            "pivot vertex {about} is not an endpoint of the support edge {}-{}",
            e.vertices[0], e.vertices[1]
        )));
    }
    let c = to_world(&from.pose, &object.hull.vertices[about]);
    let instants = sampling.one(|| Instant {
        primitive: Primitive::Pivot,
        pose: from.pose,
        support_kind: SupportKind::Edge,
        support: e.vertices.to_vec(),
        velocities: turning_velocities(object, &from.pose, &e.vertices, &c, angle),
        angle: 0.0,
        swept: Vec::new(),
    });
    let c0 = Vector3::new(c.x, c.y, 0.0);
    let to = Placement {
        pose: rotate_about(&from.pose, &c0, &Vector3::z_axis(), angle),
        stance: from.stance,
    };
    Ok((instants, to))
}
