//! `graspless inspect`: mass properties, faces, edges and vertices of a model.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use serde::Serialize;

use super::Outcome;
use super::terminal::{self, say};
use graspless::geometry::MassSpec;
use graspless::io::{load_model, object_from_model};
use graspless::numeric::{clean, clean3};

#[derive(Debug, Args)]
pub(crate) struct InspectArgs {
    /// Model file (.obj, .stl, .urdf).
    model: PathBuf,
    /// Mass (kg) for uniform density (default: the URDF inertial, else 1 kg).
    #[arg(long, conflicts_with = "density", allow_hyphen_values = true)]
    mass: Option<f64>,
    /// Density (kg/m^3) instead of a mass.
    #[arg(long, allow_hyphen_values = true)]
    density: Option<f64>,
    /// Print JSON instead of tables.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct FaceJson {
    index: usize,
    normal: [f64; 3],
    area: f64,
    vertices: Vec<usize>,
    stable: bool,
    margin: f64,
    /// Fraction of the face's area that is the object's real surface (fingers go only there).
    material: f64,
}

#[derive(Serialize)]
struct EdgeJson {
    vertices: [usize; 2],
    faces: [usize; 2],
    rolling_angle_deg: f64,
}

#[derive(Serialize)]
struct InspectJson {
    model: String,
    mass: f64,
    center_of_mass: [f64; 3],
    inertia: [[f64; 3]; 3],
    hulled: bool,
    vertices: Vec<[f64; 3]>,
    faces: Vec<FaceJson>,
    edges: Vec<EdgeJson>,
}

pub(crate) fn run(args: &InspectArgs) -> Result<Outcome> {
    let spec = match (args.mass, args.density) {
        (Some(m), _) => Some(MassSpec::Mass(m)),
        (None, Some(d)) => Some(MassSpec::Density(d)),
        (None, None) => None,
    };
    if let Some(MassSpec::Mass(v) | MassSpec::Density(v)) = spec
        && !(v.is_finite() && v > 0.0)
    {
        anyhow::bail!("--mass/--density: must be a positive number (got {v})");
    }
    let model = load_model(&args.model)?;
    // Without a mass: the URDF inertial, else 1 kg.
    let spec = spec.or_else(|| model.inertial.is_none().then_some(MassSpec::Mass(1.0)));
    let (object, warnings) = object_from_model(&args.model, model, spec)?;
    for w in &warnings {
        say!("warning: {}", terminal::shown(w));
    }
    let h = &object.hull;
    let report = InspectJson {
        model: args.model.display().to_string(),
        mass: clean(object.mass.mass),
        center_of_mass: clean3(&object.mass.center_of_mass),
        // Noise below 1e-12 of the tensor's own size is zero (an absolute floor zeroed the whole
        // tensor of a 1e-6 kg, 0.1 mm object).
        inertia: {
            let j = &object.mass.inertia;
            let size = j.abs().max();
            [0, 1, 2].map(|r| {
                [0, 1, 2].map(|c| {
                    if j[(r, c)].abs() < 1e-12 * size {
                        0.0
                    } else {
                        j[(r, c)]
                    }
                })
            })
        },
        hulled: object.hulled,
        vertices: h.vertices.iter().map(clean3).collect(),
        faces: h
            .faces
            .iter()
            .enumerate()
            .map(|(i, f)| FaceJson {
                index: i,
                normal: clean3(&f.normal),
                area: clean(f.area),
                vertices: f.vertices.clone(),
                stable: f.is_stable(),
                margin: clean(f.margin),
                material: clean(object.material.as_ref().map_or(1.0, |m| m.coverage(h, i))),
            })
            .collect(),
        edges: h
            .edges
            .iter()
            .map(|e| EdgeJson {
                vertices: e.vertices,
                faces: e.faces,
                rolling_angle_deg: clean(e.rolling_angle.to_degrees()),
            })
            .collect(),
    };
    let mut out = std::io::BufWriter::new(terminal::stdout());
    if args.json {
        out.write_all(graspless::io::to_json(&report, false)?.as_bytes())?;
        writeln!(out)?;
    } else {
        let m = &report;
        writeln!(out, "{}", terminal::shown(&m.model))?;
        writeln!(
            out,
            "  mass {} kg, centre of mass (model frame) {:?} m",
            six(m.mass),
            m.center_of_mass
        )?;
        writeln!(out, "  inertia about the centre of mass (kg m^2):")?;
        for r in &m.inertia {
            writeln!(
                out,
                "    [{:>12} {:>12} {:>12}]",
                six(r[0]),
                six(r[1]),
                six(r[2])
            )?;
        }
        if m.hulled {
            writeln!(
                out,
                "  (non-convex input: its convex hull is used for contacts with the table; fingers go only\n   on real surface, the `material` share of each face)"
            )?;
        }
        writeln!(out, "  vertices (object frame, m):")?;
        for (i, v) in m.vertices.iter().enumerate() {
            writeln!(
                out,
                "    {i:>3}  [{:>9.4} {:>9.4} {:>9.4}]",
                v[0], v[1], v[2]
            )?;
        }
        writeln!(out, "  faces:")?;
        writeln!(
            out,
            "    {:>3}  {:<27} {:>9}  {:<7} {:>9}  {:>8}  vertices",
            "#", "outward normal", "area m^2", "stable", "margin m", "material"
        )?;
        for f in &m.faces {
            let n = format!("[{:.4} {:.4} {:.4}]", f.normal[0], f.normal[1], f.normal[2]);
            writeln!(
                out,
                "    {:>3}  {:<27} {:>9.4}  {:<7} {:>9.4}  {:>7.0}%  {:?}",
                f.index,
                n,
                f.area,
                if f.stable { "yes" } else { "no" },
                f.margin,
                100.0 * f.material,
                f.vertices
            )?;
        }
        writeln!(out, "  edges:")?;
        for e in &m.edges {
            writeln!(
                out,
                "    vertices {:>3}-{:<3}  faces {:>3}/{:<3}  rolling angle {:>8.3} deg",
                e.vertices[0], e.vertices[1], e.faces[0], e.faces[1], e.rolling_angle_deg
            )?;
        }
    }
    out.flush()?;
    Ok(Outcome::Success)
}

/// Six decimals from 1e-3 to 1e7 (as the paper's objects print), else six significant digits in
/// scientific notation: a 1e-9 kg object does not read `0.000000`.
fn six(v: f64) -> String {
    graspless::numeric::fixed_or_scientific(v, 6, 1e-3)
}
