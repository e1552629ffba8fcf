//! Model files: Wavefront OBJ (tobj), STL ASCII/binary (stl_io) and URDF (urdf-rs).
//!
//! URDF: the first link with a `<collision>` element is used (its first collision geometry, moved by
//! the collision `<origin>`). Boxes become boxes, cylinders prisms with [`CYLINDER_SIDES`] sides, meshes
//! are read relative to the URDF file (`package://NAME/...` is resolved to the nearest ancestor
//! directory named `NAME`; there is no ROS look-up). Spheres and capsules are not polyhedra and are
//! refused. The link's `<inertial>` is returned when its mass is positive.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use crate::error::{Error, Result};
use crate::geometry::{MassProperties, TriangleMesh, box_mesh, prism_mesh};

/// Sides of the prism that stands for a URDF cylinder.
pub const CYLINDER_SIDES: usize = 24;

/// A model as read from a file: its mesh in the model frame and, from a URDF, its inertial.
#[derive(Debug, Clone)]
pub struct LoadedModel {
    /// The mesh (model frame, m).
    pub mesh: TriangleMesh,
    /// Mass properties given by the file (URDF `<inertial>`), if any.
    pub inertial: Option<MassProperties>,
}

fn bad(path: &Path, message: impl Into<String>) -> Error {
    Error::Syntax {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// Read a model file (`.obj`, `.stl`, `.urdf`; by extension, case-insensitive).
pub fn load_model(path: &Path) -> Result<LoadedModel> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    // Only the bytes read count (a device or a link to one is refused before it is opened).
    let bytes = super::bounded::read_bounded(
        path,
        MAX_MODEL_BYTES,
        "models (simplify the mesh: only its convex hull is used for contacts)",
    )?;
    let model = match ext.as_deref() {
        Some("obj") => LoadedModel {
            mesh: load_obj(path, &bytes)?,
            inertial: None,
        },
        Some("stl") => LoadedModel {
            mesh: load_stl(path, &bytes)?,
            inertial: None,
        },
        Some("urdf") => load_urdf(path, &bytes)?,
        _ => {
            return Err(bad(
                path,
                "unknown model type: expected .obj, .stl or .urdf",
            ));
        }
    };
    check_mesh(path, &model.mesh)?;
    Ok(model)
}

/// Largest model file read (bytes).
pub const MAX_MODEL_BYTES: u64 = 200_000_000;
/// Most mesh vertices and triangles.
pub const MAX_MESH_ELEMENTS: usize = 2_000_000;

/// Refuse a mesh of more than [`MAX_MESH_ELEMENTS`] vertices or triangles (`at_least`: the counts
/// are lower bounds, counted before the file is parsed).
fn element_counts(path: &Path, vertices: usize, triangles: usize, at_least: bool) -> Result<()> {
    if vertices > MAX_MESH_ELEMENTS || triangles > MAX_MESH_ELEMENTS {
        let counts = if at_least {
            format!("at least {vertices} vertices and {triangles} triangles")
        } else {
            format!("{vertices} vertices and {triangles} triangles")
        };
        return Err(bad(
            path,
            format!("{counts}; at most {MAX_MESH_ELEMENTS} of each are supported"),
        ));
    }
    Ok(())
}

fn check_mesh(path: &Path, mesh: &TriangleMesh) -> Result<()> {
    element_counts(path, mesh.vertices.len(), mesh.triangles.len(), false)?;
    if mesh
        .vertices
        .iter()
        .any(|v| !v.iter().all(|c| c.is_finite()))
    {
        return Err(bad(
            path,
            "vertex coordinates must be finite (NaN or infinity found)",
        ));
    }
    let max = crate::validate::MAX_COORDINATE;
    if let Some(c) = mesh
        .vertices
        .iter()
        .flat_map(|v| v.iter())
        .find(|c| c.abs() > max)
    {
        return Err(bad(
            path,
            format!(
                "vertex coordinates must be at most {} m in magnitude (got {} m): check the \
                 model's units",
                crate::numeric::readable(max),
                crate::numeric::readable(*c)
            ),
        ));
    }
    let n = mesh.vertices.len() as u32;
    if let Some(t) = mesh.triangles.iter().find(|t| t.iter().any(|&i| i >= n)) {
        return Err(bad(
            path,
            format!("triangle {t:?} refers to a missing vertex ({n} vertices)"),
        ));
    }
    if mesh.triangles.is_empty() {
        return Err(bad(path, "the mesh has no triangles"));
    }
    Ok(())
}

/// An OBJ's geometry. Material libraries (`mtllib`) are never opened: only the geometry is used.
fn load_obj(path: &Path, bytes: &[u8]) -> Result<TriangleMesh> {
    // Counted before parsing, so that an oversized mesh is refused without building it (a
    // 155 MB OBJ peaked at 900 MB in the reader first): each `v` line is a vertex, each `f` line
    // at least one triangle.
    let (mut v, mut f) = (0, 0);
    for line in bytes.split(|&b| b == b'\n') {
        match line.trim_ascii_start() {
            [b'v', b' ' | b'\t', ..] => v += 1,
            [b'f', b' ' | b'\t', ..] => f += 1,
            _ => {}
        }
    }
    element_counts(path, v, f, true)?;
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let no_materials = |_: &Path| -> tobj::MTLLoadResult { Ok((Vec::new(), Default::default())) };
    let (models, _materials) =
        tobj::load_obj_buf(&mut std::io::Cursor::new(bytes), &opts, no_materials)
            .map_err(|e| bad(path, format!("invalid OBJ: {e}")))?;
    let mut mesh = TriangleMesh {
        vertices: Vec::new(),
        triangles: Vec::new(),
    };
    for m in &models {
        let base = mesh.vertices.len() as u32;
        let p = &m.mesh.positions;
        mesh.vertices
            .extend(p.chunks_exact(3).map(|c| Vector3::new(c[0], c[1], c[2])));
        mesh.triangles.extend(
            m.mesh
                .indices
                .chunks_exact(3)
                .map(|c| [base + c[0], base + c[1], base + c[2]]),
        );
    }
    if mesh.vertices.is_empty() {
        // tobj keeps only the vertices that face lines use.
        let listed = bytes
            .split(|&b| b == b'\n')
            .filter(|l| l.trim_ascii_start().starts_with(b"v "))
            .count();
        return Err(bad(
            path,
            if listed > 0 {
                format!(
                    "invalid OBJ: {listed} vertex lines but no face (`f`) lines using them; only \
                     faces' vertices are read (a point cloud needs faces, e.g. of its convex hull)"
                )
            } else {
                "invalid OBJ: no vertices".to_string()
            },
        ));
    }
    Ok(mesh)
}

fn load_stl(path: &Path, bytes: &[u8]) -> Result<TriangleMesh> {
    // A binary STL says its triangle count after its 80-byte header (50 bytes per triangle).
    if let Some(n) = bytes
        .get(80..84)
        .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
        && bytes.len() == 84 + 50 * n
    {
        element_counts(path, 0, n, true)?;
    }
    let stl = stl_io::read_stl(&mut std::io::Cursor::new(bytes))
        .map_err(|e| bad(path, format!("invalid STL: {e}")))?;
    Ok(TriangleMesh {
        vertices: stl
            .vertices
            .iter()
            .map(|v| Vector3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2])))
            .collect(),
        triangles: stl
            .faces
            .iter()
            .map(|t| t.vertices.map(|i| i as u32))
            .collect(),
    })
}

fn pose_of(origin: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = *origin.xyz;
    let [r, p, yaw] = *origin.rpy;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, yaw),
    )
}

fn resolve_mesh_path(urdf: &Path, filename: &str) -> Result<PathBuf> {
    let dir = urdf.parent().unwrap_or(Path::new("."));
    let candidate = if let Some(rest) = filename.strip_prefix("package://") {
        let (pkg, inner) = rest.split_once('/').unwrap_or((rest, ""));
        dir.ancestors()
            .find(|a| a.file_name().is_some_and(|n| n == pkg))
            .map(|a| a.join(inner))
            .ok_or_else(|| {
                bad(urdf, format!("mesh {filename}: no ancestor directory named `{pkg}` (no ROS look-up is done)"))
            })?
    } else if let Some(p) = filename.strip_prefix("file://") {
        PathBuf::from(p)
    } else {
        dir.join(filename)
    };
    if !candidate.exists() {
        return Err(bad(
            urdf,
            format!("mesh file {} does not exist", candidate.display()),
        ));
    }
    Ok(candidate)
}

fn load_urdf(path: &Path, bytes: &[u8]) -> Result<LoadedModel> {
    let text = std::str::from_utf8(bytes).map_err(|_| bad(path, "invalid URDF: not UTF-8 text"))?;
    super::xml_shape::check_xml_shape(text).map_err(|e| bad(path, format!("invalid URDF: {e}")))?;
    let robot =
        urdf_rs::read_from_string(text).map_err(|e| bad(path, format!("invalid URDF: {e}")))?;
    let link = robot
        .links
        .iter()
        .find(|l| !l.collision.is_empty())
        .ok_or_else(|| bad(path, "no link has a <collision> geometry"))?;
    let collision = &link.collision[0];
    let mesh = match &collision.geometry {
        urdf_rs::Geometry::Box { size } => {
            if !size.iter().all(|c| c.is_finite() && *c > 0.0) {
                return Err(bad(
                    path,
                    format!("box size {:?} must be three positive numbers (m)", **size),
                ));
            }
            box_mesh(**size)
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            if !(radius.is_finite() && *radius > 0.0 && length.is_finite() && *length > 0.0) {
                return Err(bad(
                    path,
                    format!("cylinder radius {radius} and length {length} must be positive (m)"),
                ));
            }
            prism_mesh(*radius, *length, CYLINDER_SIDES)
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let file = resolve_mesh_path(path, filename)?;
            // A URDF's mesh is a mesh file: naming a URDF (itself, or one that names it back)
            // would recurse without end.
            let ext = file
                .extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase);
            if !matches!(ext.as_deref(), Some("obj") | Some("stl")) {
                return Err(bad(
                    path,
                    format!(
                        "mesh {filename}: a URDF mesh must be an .obj or .stl file (URDFs cannot include URDFs)"
                    ),
                ));
            }
            let inner = load_model(&file).map_err(|e| e.in_file(path))?;
            let s = scale.map_or(Vector3::repeat(1.0), |s| Vector3::from(*s));
            inner.mesh.scaled(&s)
        }
        other => {
            let kind = match other {
                urdf_rs::Geometry::Sphere { .. } => "a sphere",
                urdf_rs::Geometry::Capsule { .. } => "a capsule",
                _ => "this geometry",
            };
            return Err(bad(
                path,
                format!(
                    "link `{}`: collision geometry is {kind}, not a polyhedron (use a box, cylinder or mesh)",
                    link.name
                ),
            ));
        }
    }
    .transformed(&pose_of(&collision.origin));
    let i = &link.inertial;
    let t = &i.inertia;
    let given = i.mass.value != 0.0
        || [t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz]
            .iter()
            .any(|v| *v != 0.0);
    if given {
        // An <inertial> element (urdf-rs reads a missing one as all zeros): validate it.
        if !(i.mass.value.is_finite() && i.mass.value > 0.0) {
            return Err(bad(
                path,
                format!(
                    "<inertial> mass {} must be a positive number (kg)",
                    i.mass.value
                ),
            ));
        }
        let j = Matrix3::new(
            t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
        );
        if !j.iter().all(|v| v.is_finite()) || j.symmetric_eigenvalues().min() <= 0.0 {
            return Err(bad(
                path,
                "<inertial> inertia must be symmetric positive definite (kg m^2)",
            ));
        }
    }
    let inertial = given.then(|| {
        let pose = pose_of(&i.origin);
        let t = &i.inertia;
        let local = Matrix3::new(
            t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
        );
        let r = pose.rotation.to_rotation_matrix();
        MassProperties {
            mass: i.mass.value,
            center_of_mass: pose.translation.vector,
            inertia: r.matrix() * local * r.matrix().transpose(),
        }
    });
    Ok(LoadedModel { mesh, inertial })
}

/// A model file turned into a [`crate::geometry::RigidObject`], with the warnings to show the user.
///
/// Mass: `spec` (uniform density over the mesh) when given, else the URDF `<inertial>`; a mesh file
/// without either is an error.
pub fn load_object(
    path: &Path,
    spec: Option<crate::geometry::MassSpec>,
) -> Result<(crate::geometry::RigidObject, Vec<String>)> {
    object_from_model(path, load_model(path)?, spec)
}

/// [`load_object`] for a model already read from `path`.
pub fn object_from_model(
    path: &Path,
    model: LoadedModel,
    spec: Option<crate::geometry::MassSpec>,
) -> Result<(crate::geometry::RigidObject, Vec<String>)> {
    let mut warnings = Vec::new();
    let mass = match (spec, model.inertial) {
        (Some(spec), _) if !model.mesh.is_closed() => {
            // Uniform density over an open or inconsistently wound surface has no meaning; use
            // the solid convex hull and say so.
            warnings.push(format!(
                "{}: the mesh is not a closed, consistently wound surface; its mass properties are \
                 those of its convex hull",
                path.display()
            ));
            let hull = crate::geometry::hull_mesh(&model.mesh).map_err(|e| e.in_file(path))?;
            MassProperties::of_mesh(&hull, spec).map_err(|e| e.in_file(path))?
        }
        (Some(spec), _) => {
            MassProperties::of_mesh(&model.mesh, spec).map_err(|e| e.in_file(path))?
        }
        (None, Some(inertial)) => inertial,
        (None, None) => {
            return Err(bad(
                path,
                "no mass: give `mass` or `density` (or use a URDF with <inertial>)",
            ));
        }
    };
    let object =
        crate::geometry::RigidObject::new(&model.mesh, mass).map_err(|e| e.in_file(path))?;
    if object.hulled && model.mesh.is_closed() {
        warnings.push(format!(
            "{}: the mesh is not convex; its convex hull is used for contacts",
            path.display()
        ));
    }
    Ok((object, warnings))
}
