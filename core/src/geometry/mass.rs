//! Mass properties of a uniform-density solid bounded by a triangle mesh.

use nalgebra::{Matrix3, Vector3};
use parry3d_f64::mass_properties::MassProperties as ParryMass;
use parry3d_f64::math::Vector as PVec;

use super::mesh::TriangleMesh;
use crate::error::{Error, Result};

/// Mass, centre of mass and inertia tensor of a rigid object.
#[derive(Debug, Clone, PartialEq)]
pub struct MassProperties {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the model frame (m).
    pub center_of_mass: Vector3<f64>,
    /// Inertia tensor about the centre of mass, model axes (kg m^2), full 3x3.
    pub inertia: Matrix3<f64>,
}

/// How much the object weighs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MassSpec {
    /// Total mass (kg).
    Mass(f64),
    /// Uniform density (kg/m^3).
    Density(f64),
}

impl MassProperties {
    /// Mass properties of the solid bounded by `mesh`, uniform density (computed by parry from the
    /// mesh's signed volume, so triangle orientation does not matter as long as it is consistent).
    pub fn of_mesh(mesh: &TriangleMesh, spec: MassSpec) -> Result<MassProperties> {
        let volume = mesh.signed_volume().abs();
        let extent = bounding_size(mesh);
        if !volume.is_finite() || volume <= 1e-12 * extent.powi(3) {
            return Err(Error::invalid(
                "mesh",
                format!("zero volume ({volume:e} m^3): the mesh encloses no solid"),
            ));
        }
        let density = match spec {
            MassSpec::Mass(m) => m / volume,
            MassSpec::Density(d) => d,
        };
        // Computed at unit density on the mesh scaled to about unit size (by a power of two, so
        // exactly), then scaled back: parry's principal-axis decomposition has absolute
        // thresholds, which for a 1e-6 kg block swapped two principal moments.
        let unit = 2f64.powi(extent.log2().round() as i32);
        let vertices: Vec<PVec> = mesh
            .vertices
            .iter()
            .map(|v| PVec::new(v.x / unit, v.y / unit, v.z / unit))
            .collect();
        let mp = ParryMass::from_trimesh(1.0, &vertices, &mesh.triangles);
        let com = Vector3::new(mp.local_com.x, mp.local_com.y, mp.local_com.z) * unit;
        let i = mp.reconstruct_inertia_matrix();
        let inertia = Matrix3::new(
            i.x_axis.x, i.y_axis.x, i.z_axis.x, i.x_axis.y, i.y_axis.y, i.z_axis.y, i.x_axis.z,
            i.y_axis.z, i.z_axis.z,
        ) * (density * unit.powi(5));
        Ok(MassProperties {
            mass: mp.mass() * unit.powi(3) * density,
            center_of_mass: com,
            inertia: (inertia + inertia.transpose()) * 0.5,
        })
    }
}

/// Largest side of the axis-aligned bounding box (m).
pub fn bounding_size(mesh: &TriangleMesh) -> f64 {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for v in &mesh.vertices {
        lo = lo.inf(v);
        hi = hi.sup(v);
    }
    (hi - lo).max()
}
