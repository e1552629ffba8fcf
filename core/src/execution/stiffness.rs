//! Contact stiffnesses of the execution model and their checks. Task and script files set them in
//! an `[execution]` section (any subset of the fields, N/m); the plan records them in
//! `analysis.stiffness` when one differs from its default.

use super::instant::Role;
use crate::error::{Error, Result};
use crate::geometry::RigidObject;
use crate::numeric::readable;
use crate::states::ContactParams;

/// Contact stiffnesses (N/m) of the compliant model, per contact point. Defaults: a stiff table
/// (1e6 N/m normal and tangential, a hard surface), position fingers as servos of 1e5 N/m along
/// and across their normal, force fingers with 1e5 N/m across it (a force-controlled fingertip
/// still holds its point sideways, as the physics replay's do; with 1e3 N/m the model loses most
/// slides whose fingers press from above).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Stiffness {
    /// Normal stiffness of each table contact (N/m).
    pub table_normal: f64,
    /// Tangential stiffness of each table contact while it sticks (N/m).
    pub table_tangential: f64,
    /// Normal stiffness of a position finger's servo (N/m).
    pub position_normal: f64,
    /// Tangential stiffness of a position finger's servo (N/m).
    pub position_tangential: f64,
    /// Passive tangential stiffness of a force finger (N/m).
    pub force_tangential: f64,
}

impl Default for Stiffness {
    fn default() -> Self {
        Stiffness {
            table_normal: 1e6,
            table_tangential: 1e6,
            position_normal: 1e5,
            position_tangential: 1e5,
            force_tangential: 1e5,
        }
    }
}

/// Largest ratio between two stiffnesses of one model: beyond it the elastic problem is too
/// ill-conditioned for its solver's tolerances.
pub const MAX_STIFFNESS_RATIO: f64 = 1e6;

/// Smallest deflection scale of the model, as a fraction of the object's radius: the force
/// scale over the largest stiffness must deflect a contact by at least this much, or the model's
/// displacements fall into the rounding of the contact points' coordinates (at about 1e-16 its
/// solves fail).
pub const MIN_DEFLECTION: f64 = 1e-12;

impl Stiffness {
    /// Whether every stiffness is its default (the plan file then omits them).
    pub fn is_default(&self) -> bool {
        *self == Stiffness::default()
    }

    /// The stiffnesses with their names, in field order.
    pub fn named(&self) -> [(&'static str, f64); 5] {
        [
            ("table_normal", self.table_normal),
            ("table_tangential", self.table_tangential),
            ("position_normal", self.position_normal),
            ("position_tangential", self.position_tangential),
            ("force_tangential", self.force_tangential),
        ]
    }

    /// The normal stiffness (`None` for a force finger, which pushes its command) and the
    /// tangential stiffness (N/m) of a contact in `role`.
    pub fn of(&self, role: &Role) -> (Option<f64>, f64) {
        match role {
            Role::Table { .. } => (Some(self.table_normal), self.table_tangential),
            Role::Position => (Some(self.position_normal), self.position_tangential),
            Role::Force { .. } => (None, self.force_tangential),
        }
    }

    /// The largest of the stiffnesses (N/m): the unit of the model's scaled stiffnesses.
    pub fn largest(&self) -> f64 {
        self.named().iter().map(|n| n.1).fold(0.0, f64::max)
    }

    /// Errors (naming the field, under `prefix`) when a stiffness is not a positive finite number
    /// or two are more than [`MAX_STIFFNESS_RATIO`] apart; the stiffnesses otherwise.
    pub fn validated(self, prefix: &str) -> Result<Stiffness> {
        let field = |name: &str| format!("{prefix}{name}");
        for (name, k) in self.named() {
            if !(k.is_finite() && k > 0.0) {
                return Err(Error::invalid(
                    field(name),
                    format!("{} is not a positive finite stiffness (N/m)", readable(k)),
                ));
            }
        }
        let (lo, hi) =
            self.named()
                .into_iter()
                .fold((("", f64::INFINITY), ("", 0.0)), |(lo, hi), (n, k)| {
                    (
                        if k < lo.1 { (n, k) } else { lo },
                        if k > hi.1 { (n, k) } else { hi },
                    )
                });
        if hi.1 > MAX_STIFFNESS_RATIO * lo.1 {
            // Name the one the user set: the one that is not its default, if only one of the two.
            let default = Stiffness::default().named();
            let set = |name: &str, k: f64| default.iter().any(|d| d.0 == name && d.1 != k);
            let (named, other, above) = if set(lo.0, lo.1) && !set(hi.0, hi.1) {
                (lo, hi, "less than 1/")
            } else {
                (hi, lo, "more than ")
            };
            return Err(Error::invalid(
                field(named.0),
                format!(
                    "{} N/m is {above}{MAX_STIFFNESS_RATIO:e} times {} ({} N/m): the elastic \
                     problem would be ill-conditioned",
                    readable(named.1),
                    field(other.0),
                    readable(other.1)
                ),
            ));
        }
        Ok(self)
    }

    /// [`Stiffness::validated`], then [`Stiffness::deflecting`] at the force scale of `object`
    /// under `params` (the larger of its weight and the fingers' force limit), both under `prefix`:
    /// the check a task and a script make of their `[execution]` section.
    pub fn validated_for(
        self,
        prefix: &str,
        object: &RigidObject,
        params: &ContactParams,
    ) -> Result<Stiffness> {
        let force_scale = (object.mass.mass * params.gravity).max(params.max_normal_force);
        self.validated(prefix)?
            .deflecting(prefix, force_scale, object.radius())
    }

    /// Errors (naming the stiffest field, under `prefix`) when the force scale `force_scale` (N:
    /// the largest of the weight and the force limits) deflects the stiffest contact by less than
    /// [`MIN_DEFLECTION`] of the object's radius `radius` (m); the stiffnesses otherwise. Only
    /// the ratio of forces to stiffnesses matters to the model: scaling both keeps its answers.
    fn deflecting(self, prefix: &str, force_scale: f64, radius: f64) -> Result<Stiffness> {
        let (name, k) = self
            .named()
            .into_iter()
            .fold(("", 0.0), |a, b| if b.1 > a.1 { b } else { a });
        let delta = force_scale / k;
        if delta < MIN_DEFLECTION * radius {
            return Err(Error::invalid(
                format!("{prefix}{name}"),
                format!(
                    "{} N/m deflects by {delta:.1e} m under the force scale of {} N, below \
                     {MIN_DEFLECTION:e} of the object's radius ({radius:.3} m): the model's \
                     deflections would drown in the rounding of its coordinates",
                    readable(k),
                    readable(force_scale),
                ),
            ));
        }
        Ok(self)
    }
}
