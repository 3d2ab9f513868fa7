//! Writing a [`Scene`] back to the TOML scene format (the format of `polylight_render`'s
//! crate docs), so that [`Scene::parse`] of the text gives the same scene.
//!
//! Numbers are written with Rust's shortest round-trip formatting, so every f64 reads back
//! bit-identical. Lights are written as world-space `vertices` (the edited polygon, whatever
//! shape it came from); materials, objects and the camera key by key.

use glam::DVec3;
use polylight_render::{Scene, Shape};
use std::fmt::Write;

/// Why a scene could not be written.
#[derive(Debug, thiserror::Error)]
pub enum SaveError {
    /// The scene has a glTF mesh object, whose file path the loaded scene does not keep.
    #[error("object[{0}] is a glTF mesh: saving meshes is not supported yet (the scene does not keep its path)")]
    Mesh(usize),
    /// Writing the file failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The reason.
        source: std::io::Error,
    },
}

/// The scene as TOML text.
pub fn to_toml(scene: &Scene) -> Result<String, SaveError> {
    let mut out = String::from("# Written by `polylight view`.\n\n[camera]\n");
    let c = &scene.camera;
    key_vec(&mut out, "position", c.position);
    key_vec(&mut out, "look_at", c.look_at);
    key_vec(&mut out, "up", c.up);
    key_num(&mut out, "fov_y_deg", c.fov_y_deg);
    key_num(&mut out, "exposure_ev", c.exposure_ev);
    for m in &scene.materials {
        out.push_str("\n[[material]]\n");
        let _ = writeln!(out, "name = {}", quote(&m.name));
        key_vec(&mut out, "base_color", m.base_color);
        key_num(&mut out, "roughness", m.roughness);
        key_num(&mut out, "metallic", m.metallic);
    }
    for (i, o) in scene.objects.iter().enumerate() {
        let shape = match o.shape {
            Shape::Plane => "plane",
            Shape::Box => "box",
            Shape::Sphere => "sphere",
            Shape::Mesh(_) => return Err(SaveError::Mesh(i)),
        };
        out.push_str("\n[[object]]\n");
        let _ = writeln!(out, "shape = \"{shape}\"");
        key_vec(&mut out, "translation", o.transform.translation);
        key_vec(&mut out, "rotation_deg", o.transform.rotation_deg);
        key_vec(&mut out, "scale", o.transform.scale);
        // The scene resolved names to indices; names are unique, so the index names it.
        let _ = writeln!(out, "material = {}", quote(&scene.materials[o.material].name));
    }
    for l in &scene.lights {
        out.push_str("\n[[light]]\nvertices = [");
        for (k, v) in l.vertices.iter().enumerate() {
            out.push_str(if k == 0 { "" } else { ", " });
            out.push_str(&vec3(*v));
        }
        out.push_str("]\n");
        key_vec(&mut out, "color", l.color);
        key_num(&mut out, "intensity", l.intensity);
        let _ = writeln!(out, "two_sided = {}", l.two_sided);
    }
    Ok(out)
}

/// Writes [`to_toml`] of `scene` to `path`.
pub fn save(scene: &Scene, path: &std::path::Path) -> Result<(), SaveError> {
    let text = to_toml(scene)?;
    std::fs::write(path, text).map_err(|source| SaveError::Io { path: path.display().to_string(), source })
}

fn key_num(out: &mut String, key: &str, x: f64) {
    let _ = writeln!(out, "{key} = {}", num(x));
}

fn key_vec(out: &mut String, key: &str, v: DVec3) {
    let _ = writeln!(out, "{key} = {}", vec3(v));
}

fn vec3(v: DVec3) -> String {
    format!("[{}, {}, {}]", num(v.x), num(v.y), num(v.z))
}

/// Shortest round-trip text of a finite f64 (`{:?}` gives `1.0`, `0.1`, `1e-7`: all TOML
/// floats). A validated scene holds no NaN or infinity.
fn num(x: f64) -> String {
    format!("{x:?}")
}

/// A TOML basic string.
fn quote(s: &str) -> String {
    let mut q = String::from("\"");
    for ch in s.chars() {
        match ch {
            '"' => q.push_str("\\\""),
            '\\' => q.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(q, "\\u{:04X}", c as u32);
            }
            c => q.push(c),
        }
    }
    q.push('"');
    q
}
