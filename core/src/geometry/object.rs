//! A rigid object ready for contact analysis: mass properties plus its convex hull.

use nalgebra::{Matrix6, Vector3};

use super::convex::ConvexObject;
use super::mass::MassProperties;
use super::material::Material;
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
    /// For a non-convex mesh, where its real surface lies on each hull face (fingers are placed
    /// only there); `None`: every hull face is material.
    pub material: Option<Material>,
    /// Largest distance from the centre of mass to a hull vertex (m), computed once.
    radius: f64,
    /// The R-norm scaling `U` of the mass properties ([`crate::mechanics::scaling`]), computed once.
    scaling: Matrix6<f64>,
}

impl RigidObject {
    /// Build from a model-frame mesh and its mass properties.
    pub fn new(mesh: &TriangleMesh, mass: MassProperties) -> Result<RigidObject> {
        let hull = ConvexObject::new(&mesh.vertices, &mass.center_of_mass)?;
        let mesh_volume = mesh.signed_volume().abs();
        let material = (hull.volume() > mesh_volume * (1.0 + 1e-6)).then(|| {
            let c = mass.center_of_mass;
            let v = |i: u32| mesh.vertices[i as usize] - c;
            Material::of(&hull, mesh.triangles.iter().map(|t| t.map(v)))
        });
        RigidObject::from_parts(mass, hull, material)
    }

    /// An object from its mass properties, hull and (for a non-convex one) material; `hulled` is
    /// whether there is material. Errors when the mass or inertia lies outside the ranges the
    /// LPs answer (mass 1e-9 to 1e15 kg, radii of gyration 1e-7 to 1e7 m, inertia positive
    /// definite to working precision) or a hull vertex lies beyond 1e6 radii of gyration.
    pub fn from_parts(
        mass: MassProperties,
        hull: ConvexObject,
        material: Option<Material>,
    ) -> Result<RigidObject> {
        let (scaling, gyration) = crate::validate::mass_properties("", mass.mass, &mass.inertia)?;
        let radius = hull.vertices.iter().map(|v| v.norm()).fold(0.0, f64::max);
        if let Some(far) = hull
            .vertices
            .iter()
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        {
            crate::validate::lever("vertices", far, gyration)?;
        }
        Ok(RigidObject {
            mass,
            hulled: material.is_some(),
            hull,
            material,
            radius,
            scaling,
        })
    }

    /// The R-norm scaling `U` (`R = U^T U = diag(I3, M J^-1)`, paper eq. 7) of the object.
    pub fn scaling(&self) -> &Matrix6<f64> {
        &self.scaling
    }

    /// Whether `p` (object frame) on hull face `face` has material under it: always for a convex
    /// object, else where a mesh triangle lies (see [`Material`]).
    pub fn has_material(&self, face: usize, p: &Vector3<f64>) -> bool {
        self.material
            .as_ref()
            .is_none_or(|m| m.contains(&self.hull, face, p))
    }

    /// Largest distance from the centre of mass to a hull vertex (m): the object's size.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}
