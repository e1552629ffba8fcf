//! A rigid object ready for contact analysis: mass properties plus its convex hull.

use super::convex::ConvexObject;
use super::mass::MassProperties;
use super::mesh::TriangleMesh;
use crate::error::Result;

/// A rigid polyhedral object. Object frame: origin at the centre of mass, model-file axes.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidObject {
    /// Mass properties (centre of mass in the model frame; inertia about it).
    pub mass: MassProperties,
    /// The convex hull used for contacts (object frame).
    pub hull: ConvexObject,
    /// True when the input mesh was not convex (its hull is used for contacts).
    pub hulled: bool,
}

impl RigidObject {
    /// Build from a model-frame mesh and its mass properties.
    pub fn new(mesh: &TriangleMesh, mass: MassProperties) -> Result<RigidObject> {
        let hull = ConvexObject::new(&mesh.vertices, &mass.center_of_mass)?;
        let mesh_volume = mesh.signed_volume().abs();
        let hulled = hull.volume() > mesh_volume * (1.0 + 1e-6);
        Ok(RigidObject { mass, hull, hulled })
    }

    /// Largest distance from the centre of mass to a hull vertex (m): the object's size.
    pub fn radius(&self) -> f64 {
        self.hull
            .vertices
            .iter()
            .map(|v| v.norm())
            .fold(0.0, f64::max)
    }
}
