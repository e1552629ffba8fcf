//! The scene file (`docs/design.md` section 5): TOML or JSON, chosen by extension. Unknown fields are errors.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::mechanics::{ContactInput, Scene};

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.8]
}

fn default_cone_edges() -> usize {
    6
}

/// Object mass properties of a scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// Mass (kg).
    pub mass: f64,
    /// Inertia tensor about the centre of mass, object frame (kg m^2).
    pub inertia: [[f64; 3]; 3],
}

/// One object-environment contact of a scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// Contact point, object frame (m).
    pub point: [f64; 3],
    /// Inward normal (normalised on load).
    pub normal: [f64; 3],
    /// Friction coefficient.
    pub friction: f64,
    /// Velocity of the object's material point (m/s); a non-zero tangential part means sliding.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<[f64; 3]>,
}

/// One finger of a scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FingerSpec {
    /// Fingertip contact point, object frame (m).
    pub point: [f64; 3],
    /// Inward normal (normalised on load).
    pub normal: [f64; 3],
    /// Friction coefficient.
    pub friction: f64,
    /// Normal-force limit (N).
    pub max_normal_force: f64,
}

/// A scene file as written on disk (and embedded in every plan step).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// Gravity acceleration in the object frame (m/s^2).
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// Edges per friction cone.
    #[serde(default = "default_cone_edges")]
    pub cone_edges: usize,
    /// Extra known wrench `[fx, fy, fz, mx, my, mz]` (N, N m), added to `M g`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub external_wrench: Option<[f64; 6]>,
    /// Mass properties.
    pub object: ObjectSpec,
    /// Object-environment contacts.
    #[serde(default)]
    pub environment: Vec<EnvironmentSpec>,
    /// Robot fingers.
    #[serde(default)]
    pub fingers: Vec<FingerSpec>,
}

impl SceneSpec {
    /// Validate into a [`Scene`]. Errors name the field (`fingers[1].normal`, ...).
    pub fn to_scene(&self) -> Result<Scene> {
        let env: Vec<ContactInput> = self
            .environment
            .iter()
            .map(|e| ContactInput {
                point: e.point,
                normal: e.normal,
                friction: e.friction,
                velocity: e.velocity,
                max_normal_force: None,
            })
            .collect();
        let fingers: Vec<ContactInput> = self
            .fingers
            .iter()
            .map(|f| ContactInput {
                point: f.point,
                normal: f.normal,
                friction: f.friction,
                velocity: None,
                max_normal_force: Some(f.max_normal_force),
            })
            .collect();
        Scene::new(
            self.object.mass,
            self.object.inertia,
            self.gravity,
            self.external_wrench,
            self.cone_edges,
            &env,
            &fingers,
        )
    }
}

impl From<&Scene> for SceneSpec {
    fn from(s: &Scene) -> SceneSpec {
        let v3 = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
        let external = (s.external_wrench != nalgebra::Vector6::zeros()).then(|| {
            let w = &s.external_wrench;
            [w[0], w[1], w[2], w[3], w[4], w[5]]
        });
        SceneSpec {
            gravity: v3(&s.gravity),
            cone_edges: s.cone_edges,
            external_wrench: external,
            object: ObjectSpec {
                mass: s.mass,
                inertia: [0, 1, 2].map(|r| [0, 1, 2].map(|c| s.inertia[(r, c)])),
            },
            environment: s
                .environment
                .iter()
                .map(|e| EnvironmentSpec {
                    point: v3(&e.contact.point),
                    normal: v3(&e.contact.normal),
                    friction: e.contact.friction,
                    velocity: e.is_sliding().then(|| v3(&e.tangential_velocity)),
                })
                .collect(),
            fingers: s
                .fingers
                .iter()
                .map(|f| FingerSpec {
                    point: v3(&f.contact.point),
                    normal: v3(&f.contact.normal),
                    friction: f.contact.friction,
                    max_normal_force: f.max_normal_force,
                })
                .collect(),
        }
    }
}

/// File formats, chosen by extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `.toml`
    Toml,
    /// `.json`
    Json,
}

impl Format {
    /// The format of a path, by its extension.
    pub fn of(path: &Path) -> Result<Format> {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("toml") => Ok(Format::Toml),
            Some(e) if e.eq_ignore_ascii_case("json") => Ok(Format::Json),
            _ => Err(Error::Syntax {
                path: path.to_path_buf(),
                message: "unknown file type: expected a .toml or .json extension".into(),
            }),
        }
    }
}

/// A reader's message with Rust's type names in words (`expected usize` -> `expected a whole
/// number >= 0`), for users who write task files, not Rust.
fn plain_types(msg: &str) -> String {
    let mut msg = msg.to_string();
    for (rust, words) in [
        ("usize", "a whole number >= 0"),
        ("u64", "a whole number >= 0"),
        ("u32", "a whole number >= 0"),
        ("u16", "a whole number >= 0"),
        ("u8", "a whole number >= 0"),
        ("i64", "a whole number"),
        ("i32", "a whole number"),
        ("f64", "a number"),
        ("f32", "a number"),
    ] {
        msg = msg.replace(&format!("expected {rust}"), &format!("expected {words}"));
    }
    // `expected struct TaskPlacement`: the reader's type name means nothing to the user.
    while let Some(i) = msg.find("expected struct ") {
        let name = &msg[i + "expected struct ".len()..];
        let end = name
            .find(|c: char| !c.is_alphanumeric() && c != '_')
            .unwrap_or(name.len());
        let tail = name[end..].to_string();
        msg = format!("{}expected a table of fields{tail}", &msg[..i]);
    }
    msg
}

/// Line and column (1-based) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

/// The dotted key (`planner.execution_rounds`) whose value sits at byte `offset` of a TOML text,
/// read from its line (`key = value`) and the nearest table header above it; `None` when the
/// line has no `=` before the offset.
fn toml_key_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    if !text.is_char_boundary(offset) {
        return None;
    }
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let eq = text[start..offset].find('=')?;
    let key = text[start..start + eq].trim();
    if key.is_empty() {
        return None;
    }
    let table = text[..start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| {
            l.trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim()
        });
    Some(match table {
        Some(t) if !t.is_empty() => format!("{t}.{key}"),
        _ => key.to_string(),
    })
}

/// Parse `text` (the contents of `path`) as TOML or JSON into `T`, with one-line errors that give the
/// line and column.
pub fn parse<T: serde::de::DeserializeOwned>(path: &Path, text: &str) -> Result<T> {
    let syntax = |message: String| Error::Syntax {
        path: path.to_path_buf(),
        message,
    };
    // The field path of a type or value error (`steps[3].modes[0]`), when serde knows it.
    let field = |p: &serde_path_to_error::Path| {
        let p = p.to_string();
        if p == "." || p.is_empty() {
            String::new()
        } else {
            format!("field `{p}`: ")
        }
    };
    match Format::of(path)? {
        Format::Toml => {
            let toml_error = |e: toml::de::Error, prefix: String| {
                let msg = plain_types(&e.message().trim().replace('\n', " "));
                match e.span() {
                    Some(span) => {
                        let (line, col) = line_col(text, span.start);
                        // A number the TOML reader cannot hold has no field path: the key of
                        // its line names it.
                        let prefix = match toml_key_at(text, span.start) {
                            Some(k) if prefix.is_empty() => format!("field `{k}`: "),
                            _ => prefix,
                        };
                        syntax(format!("line {line}, column {col}: {prefix}{msg}"))
                    }
                    None => syntax(format!("{prefix}{msg}")),
                }
            };
            // The text is parsed once; both passes below read the parsed tree.
            let tree = toml::de::DeTable::parse(text).map_err(|e| toml_error(e, String::new()))?;
            let value: T =
                serde_path_to_error::deserialize(toml::de::Deserializer::from(tree.clone()))
                    .map_err(|e| {
                        let prefix = field(e.path());
                        toml_error(e.into_inner(), prefix)
                    })?;
            // The TOML deserializer fills a fixed-length array from a longer one without complaint
            // (`point = [1, 1, -0.5, "junk"]`); the same document read strictly through JSON values
            // refuses it, naming the field.
            let strict = toml::Value::deserialize(toml::de::Deserializer::from(tree))
                .map_err(|e| toml_error(e, String::new()))
                .and_then(|v| serde_json::to_value(v).map_err(|e| syntax(e.to_string())))?;
            // Only length errors are taken from this pass (JSON has no NaN, so a TOML `nan`
            // reads as null here; the first pass has already accepted it and validation decides).
            if let Err(e) = serde_path_to_error::deserialize::<_, T>(strict) {
                let prefix = field(e.path());
                let inner = e.into_inner().to_string();
                if inner.starts_with("invalid length") {
                    return Err(syntax(format!("{prefix}{inner}")));
                }
            }
            Ok(value)
        }
        Format::Json => {
            let json_error = |e: serde_json::Error, prefix: String| {
                let msg = plain_types(&e.to_string());
                // serde_json appends " at line L column C"; put the position first like TOML errors.
                match msg.rfind(" at line ") {
                    Some(i) => syntax(format!(
                        "{}: {prefix}{}",
                        msg[i + 4..].replacen(" column", ", column", 1),
                        &msg[..i]
                    )),
                    None => syntax(format!("{prefix}{msg}")),
                }
            };
            let mut de = serde_json::Deserializer::from_str(text);
            let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
                let prefix = field(e.path());
                json_error(e.into_inner(), prefix)
            })?;
            de.end().map_err(|e| json_error(e, String::new()))?;
            Ok(value)
        }
    }
}

/// Load and validate a scene file.
pub fn load_scene(path: &Path) -> Result<Scene> {
    let text = super::bounded::read_text(path)?;
    let spec: SceneSpec = parse(path, &text)?;
    spec.to_scene().map_err(|e| e.in_file(path))
}
