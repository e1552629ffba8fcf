//! Script files (TOML): a model, a start placement, fingers and a list of primitives for
//! `graspless run` and `graspless sweep`. Paths are relative to the script file.

use serde::{Deserialize, Serialize};

fn default_gravity() -> f64 {
    9.8
}
fn default_cone_edges() -> usize {
    6
}
fn default_substeps() -> usize {
    6
}
fn default_tilt() -> f64 {
    20.0
}
fn default_switch_cost() -> f64 {
    1.0
}
fn default_relocation_cost() -> f64 {
    2.0
}

/// The object of a script or task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSection {
    /// Model file (`.obj`, `.stl`, `.urdf`), relative to the script.
    pub model: String,
    /// Mass (kg) for uniform density over the mesh.
    #[serde(default)]
    pub mass: Option<f64>,
    /// Density (kg/m^3), instead of `mass`.
    #[serde(default)]
    pub density: Option<f64>,
}

impl ObjectSection {
    /// The mass specification: `mass` or `density` (validated), `None` when neither is given.
    pub fn mass_spec(&self) -> crate::error::Result<Option<crate::geometry::MassSpec>> {
        use crate::geometry::MassSpec;
        use crate::validate::positive;
        match (self.mass, self.density) {
            (Some(m), None) => Ok(Some(MassSpec::Mass(positive("object.mass", m)?))),
            (None, Some(d)) => Ok(Some(MassSpec::Density(positive("object.density", d)?))),
            (None, None) => Ok(None),
            (Some(_), Some(_)) => Err(crate::error::Error::invalid(
                "object",
                "give `mass` or `density`, not both",
            )),
        }
    }
}

/// Table and gravity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSection {
    /// Gravity acceleration (m/s^2), along world -z.
    #[serde(default = "default_gravity")]
    pub gravity: f64,
    /// Object-table friction coefficient.
    pub friction: f64,
    /// Friction-cone edges.
    #[serde(default = "default_cone_edges")]
    pub cone_edges: usize,
}

impl EnvironmentSection {
    /// The contact parameters of this `[environment]` with the fingers' `friction` and
    /// `max_normal_force`, validated by the same rules for tasks and scripts (fields named as in
    /// both files): gravity in (0, 1000] m/s^2, frictions and the force limit finite and >= 0, the
    /// cone edges within their range.
    pub fn contact_params(
        &self,
        finger_friction: f64,
        max_normal_force: f64,
    ) -> crate::error::Result<crate::states::ContactParams> {
        use crate::validate::{in_range, nonneg};
        Ok(crate::states::ContactParams {
            gravity: in_range("environment.gravity", self.gravity, 0.0, 1000.0, "m/s^2")?,
            table_friction: nonneg("environment.friction", self.friction)?,
            finger_friction: nonneg("fingers.friction", finger_friction)?,
            max_normal_force: nonneg("fingers.max_normal_force", max_normal_force)?,
            cone_edges: crate::validate::cone_edges("environment.cone_edges", self.cone_edges)?,
        })
    }
}

/// The fingers of a script.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FingersSection {
    /// Finger-object friction coefficient.
    pub friction: f64,
    /// Normal-force limit (N).
    pub max_normal_force: f64,
    /// Fingertip points, model frame (m); snapped to the nearest hull face.
    pub points: Vec<[f64; 3]>,
}

/// The start placement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartSection {
    /// The resting face by index ...
    #[serde(default)]
    pub face: Option<usize>,
    /// ... or by its outward normal (model frame), which points down.
    #[serde(default)]
    pub down: Option<[f64; 3]>,
    /// Centre-of-mass position on the table `[x, y]` (m).
    #[serde(default)]
    pub position: [f64; 2],
    /// Yaw (deg) about the world z axis.
    #[serde(default)]
    pub yaw_deg: f64,
}

/// Analysis settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSection {
    /// Stability every instant must exceed (the run fails with exit 1 otherwise).
    #[serde(default)]
    pub min_stability: f64,
    /// Default sub-steps of tumbles and tilts.
    #[serde(default = "default_substeps")]
    pub tumble_substeps: usize,
    /// Default tilt (deg) of pivot stances.
    #[serde(default = "default_tilt")]
    pub pivot_tilt_deg: f64,
    /// Cost per finger whose mode changes between steps.
    #[serde(default = "default_switch_cost")]
    pub mode_switch_cost: f64,
    /// Cost per relocation.
    #[serde(default = "default_relocation_cost")]
    pub relocation_cost: f64,
    /// Choose, at each step whose stability-optimal mode vector does not execute in the
    /// execution model, an admissible one that does (on by default).
    #[serde(default = "crate::io::yes")]
    pub executable_modes: bool,
}

impl Default for AnalysisSection {
    fn default() -> Self {
        AnalysisSection {
            min_stability: 0.0,
            tumble_substeps: default_substeps(),
            pivot_tilt_deg: default_tilt(),
            mode_switch_cost: default_switch_cost(),
            relocation_cost: default_relocation_cost(),
            executable_modes: true,
        }
    }
}

/// A vertex named by hull index or by a model-frame point (the nearest hull vertex is taken).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum VertexRef {
    /// Hull vertex index.
    Index(usize),
    /// Model-frame point (m).
    Point([f64; 3]),
}

/// One primitive of a script.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "primitive", rename_all = "lowercase", deny_unknown_fields)]
pub enum MotionSpec {
    /// Translate on the table.
    Slide {
        /// Horizontal direction `[x, y]` (world).
        direction: [f64; 2],
        /// Distance (m).
        distance: f64,
    },
    /// Rotate about a vertical axis.
    Rotate {
        /// Angle (deg), counter-clockwise seen from above.
        angle_deg: f64,
        /// Axis position on the table `[x, y]` (m); default: below the centre of mass.
        #[serde(default)]
        center: Option<[f64; 2]>,
    },
    /// Tumble about a support edge onto the adjacent face.
    Tumble {
        /// The face that comes down, by index ...
        #[serde(default)]
        face: Option<usize>,
        /// ... or by its outward normal (model frame) ...
        #[serde(default)]
        down: Option<[f64; 3]>,
        /// Or the edge by its two endpoints.
        #[serde(default)]
        edge: Option<[VertexRef; 2]>,
        /// Sub-steps (default: `analysis.tumble_substeps`).
        #[serde(default)]
        substeps: Option<usize>,
    },
    /// Pivot about one endpoint of a support edge (tilting into the stance first if needed).
    Pivot {
        /// The face the object tilts towards (with the resting face it defines the support edge),
        /// by index ...
        #[serde(default)]
        face: Option<usize>,
        /// ... or by its outward normal (model frame) ...
        #[serde(default)]
        down: Option<[f64; 3]>,
        /// Or the support edge by its endpoints.
        #[serde(default)]
        edge: Option<[VertexRef; 2]>,
        /// The endpoint that sticks.
        about: VertexRef,
        /// Rotation (deg), counter-clockwise seen from above.
        angle_deg: f64,
        /// Tilt (deg) of the stance (default: `analysis.pivot_tilt_deg`).
        #[serde(default)]
        tilt_deg: Option<f64>,
        /// Sub-steps of the tilt (default: `analysis.tumble_substeps`).
        #[serde(default)]
        substeps: Option<usize>,
    },
    /// Move the fingers (only while resting stably on a face).
    Relocate {
        /// New fingertip points, model frame (m).
        points: Vec<[f64; 3]>,
    },
}

/// A script file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScriptSpec {
    /// Name written into the plan.
    #[serde(default)]
    pub name: Option<String>,
    /// The object.
    pub object: ObjectSection,
    /// Table and gravity.
    pub environment: EnvironmentSection,
    /// Fingers.
    pub fingers: FingersSection,
    /// Start placement.
    pub start: StartSection,
    /// Analysis settings.
    #[serde(default)]
    pub analysis: AnalysisSection,
    /// The primitives, in order.
    #[serde(default)]
    pub motion: Vec<MotionSpec>,
    /// The execution model's contact stiffnesses (N/m), any subset; the rest default.
    #[serde(default)]
    pub execution: crate::execution::Stiffness,
    /// What a step must keep to count as executing, any subset; the rest default.
    #[serde(default)]
    pub execution_limits: crate::execution::Limits,
}
