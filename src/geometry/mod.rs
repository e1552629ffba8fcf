//! Geometry of rigid polyhedral objects: meshes, mass properties, convex hulls with polygon faces and
//! edges. Independent of the LP code.

mod convex;
mod mass;
mod mesh;
mod object;
mod shapes;

pub use convex::{ConvexObject, Edge, Face, hull_mesh};
pub use mass::{MassProperties, MassSpec, bounding_size};
pub use mesh::TriangleMesh;
pub use object::RigidObject;
pub use shapes::{box_mesh, prism_mesh};
