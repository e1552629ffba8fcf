//! Geometry of rigid polyhedral objects: meshes, mass properties, convex hulls with polygon faces and
//! edges. Independent of the LP code.

mod convex;
mod hull;
mod mass;
mod material;
mod mesh;
mod object;
mod shapes;

pub use convex::{ConvexObject, Edge, Face, MAX_SUPPORT_CONTACTS, hull_mesh, support_subset};
pub use hull::{PLANAR_TOLERANCE, extent_of};
pub use mass::{MassProperties, MassSpec, bounding_size};
pub use material::Material;
pub use mesh::TriangleMesh;
pub use object::RigidObject;
pub use shapes::{box_mesh, prism_mesh};
