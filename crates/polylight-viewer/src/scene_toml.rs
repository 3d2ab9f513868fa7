//! Writing a [`Scene`] back to the TOML scene format (the format of `polylight_render`'s
//! crate docs), so that [`Scene::parse`] of the text gives the same scene.
//!
//! Numbers are written with Rust's shortest round-trip formatting, so every f64 reads back
//! bit-identical. Polygon lights are written as world-space `vertices` (the edited polygon,
//! whatever shape it came from), with their `texture` file if they have one; shape lights in
//! the world-space fields of the scene format (`shape = "tube"` with `p0`, `p1`, `radius`,
//! `caps`; `"sphere"` with `center`, `radius`; disks and ellipses as `"ellipse"` with `center`,
//! `axis_u`, `axis_v`, `two_sided`, since a rotated disk's semi-axes are not the ones
//! `shape = "disk"` would rebuild from its normal); materials, objects and the camera key by key.

use glam::DVec3;
use polylight::Sides;
use polylight::shape::Shape as CoreShape;
use polylight_render::{ObjectShape, Scene};
use std::fmt::Write;
use std::path::{Path, PathBuf};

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

/// The scene as TOML text, texture paths as the scene file wrote them (right for a file saved
/// in the same folder as the scene it was loaded from).
pub fn to_toml(scene: &Scene) -> Result<String, SaveError> {
    to_toml_with(scene, &|path: &str| path.to_owned())
}

/// [`to_toml`] with each texture path (as written in the loaded scene) mapped by `texture_path`.
pub fn to_toml_with(scene: &Scene, texture_path: &dyn Fn(&str) -> String) -> Result<String, SaveError> {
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
            ObjectShape::Plane => "plane",
            ObjectShape::Box => "box",
            ObjectShape::Sphere => "sphere",
            ObjectShape::Mesh(_) => return Err(SaveError::Mesh(i)),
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
        if let Some(t) = &l.texture {
            let _ = writeln!(out, "texture = {}", quote(&texture_path(&t.path)));
        }
    }
    for l in &scene.shape_lights {
        out.push_str("\n[[light]]\n");
        match &l.shape {
            CoreShape::Tube(t) => {
                out.push_str("shape = \"tube\"\n");
                key_vec(&mut out, "p0", t.p0());
                key_vec(&mut out, "p1", t.p1());
                key_num(&mut out, "radius", t.radius());
                let _ = writeln!(out, "caps = {}", t.caps());
            }
            CoreShape::Ellipse(e) => {
                out.push_str("shape = \"ellipse\"\n");
                key_vec(&mut out, "center", e.center());
                key_vec(&mut out, "axis_u", e.axis_u());
                key_vec(&mut out, "axis_v", e.axis_v());
                let _ = writeln!(out, "two_sided = {}", e.sides() == Sides::Two);
            }
            CoreShape::Sphere(s) => {
                out.push_str("shape = \"sphere\"\n");
                key_vec(&mut out, "center", s.center());
                key_num(&mut out, "radius", s.radius());
            }
        }
        key_vec(&mut out, "color", l.color);
        key_num(&mut out, "intensity", l.intensity);
    }
    Ok(out)
}

/// Writes [`to_toml`] of `scene` to `path`.
pub fn save(scene: &Scene, path: &Path) -> Result<(), SaveError> {
    save_from(scene, path, None)
}

/// Writes `scene`, loaded from a file in `scene_dir` (`None`: the working directory's scene or
/// a built-in one), to `path`. Texture paths are relative to the scene file's folder: kept as
/// written when `path` is in `scene_dir`, else made absolute, so the saved file finds them.
pub fn save_from(scene: &Scene, path: &Path, scene_dir: Option<&Path>) -> Result<(), SaveError> {
    let canonical = |p: &Path| {
        let p = if p.as_os_str().is_empty() { Path::new(".") } else { p };
        p.canonicalize().unwrap_or_else(|_| p.to_path_buf())
    };
    let source = canonical(scene_dir.unwrap_or(Path::new(".")));
    let target = canonical(path.parent().unwrap_or(Path::new(".")));
    let text = if source == target {
        to_toml(scene)?
    } else {
        to_toml_with(scene, &|p: &str| {
            let joined: PathBuf = source.join(p);
            joined.canonicalize().unwrap_or(joined).display().to_string()
        })?
    };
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
