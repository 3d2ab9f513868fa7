//! `[[object]] shape = "gltf"`: a glTF file's triangle primitives as scene objects, its
//! materials as scene materials and, with `emissive_lights = true`, its emissive surfaces as
//! lights.

use super::emissive::emissive_lights;
use super::gltf_import::{GltfError, import};
use super::object::lookup_material;
use super::raw::RawObject;
use super::source::Source;
use super::{Light, Material, Object, ObjectShape, SceneError, Transform, TriangleMesh};
use glam::DVec3;
use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// What glTF objects add to a scene while it is being read.
pub(crate) struct SceneParts<'a> {
    /// Every material so far (the file's, then generated ones).
    pub materials: &'a mut Vec<Material>,
    /// Material name to index in `materials`.
    pub by_name: &'a mut HashMap<String, usize>,
    /// Generated materials already added: (resolved glTF path, glTF material index).
    pub generated: &'a mut HashMap<(PathBuf, usize), usize>,
    /// The scene's meshes.
    pub meshes: &'a mut Vec<TriangleMesh>,
    /// Lights from emissive surfaces.
    pub lights: &'a mut Vec<Light>,
}

/// Reads the glTF object `raw` (`at` = `object[i]`, `table` its span), its `path` resolved
/// against `base_dir`; returns one [`Object`] per triangle primitive.
pub(crate) fn parse_gltf_object(
    src: &Source<'_>,
    raw: &RawObject,
    at: &str,
    table: Range<usize>,
    base_dir: &Path,
    parts: SceneParts<'_>,
) -> Result<Vec<Object>, SceneError> {
    let Some(path) = &raw.path else {
        return Err(src.error(
            table,
            format!("{at}.path"),
            "shape = \"gltf\" needs `path = \"file.gltf\"` (or .glb), relative to the scene file",
        ));
    };
    let written = path.get_ref();
    let field = format!("{at}.path");
    let resolved = base_dir.join(written);
    let file = import(&resolved).map_err(|e| {
        let message = match e {
            GltfError::Read(m) => format!("cannot read glTF `{written}`: {m}"),
            GltfError::Content(m) => format!("glTF `{written}`: {m}"),
        };
        src.error(path.span(), &field, message)
    })?;
    let transform = Transform::parse(src, raw.transform(), at)?;
    let matrix = transform.matrix();
    let mirror = matrix.matrix3.determinant() < 0.0;
    let forced = raw.material.as_ref().map(|m| lookup_material(src, m, at, parts.by_name)).transpose()?;
    let emissive = raw.emissive_lights.as_ref().is_some_and(|e| *e.get_ref());
    let lights_before = parts.lights.len();
    let mut objects = Vec::with_capacity(file.primitives.len());
    for primitive in file.primitives {
        let source = &file.materials[primitive.material];
        let material = match forced {
            Some(m) => m,
            None => *parts.generated.entry((resolved.clone(), primitive.material)).or_insert_with(|| {
                let mut name = format!("{written}#{}", source.label);
                if parts.by_name.contains_key(&name) {
                    name = format!("{name} ({at})");
                }
                while parts.by_name.contains_key(&name) {
                    name.push('\'');
                }
                parts.by_name.insert(name.clone(), parts.materials.len());
                parts.materials.push(Material {
                    name,
                    base_color: source.base_color,
                    roughness: source.roughness,
                    metallic: source.metallic,
                });
                parts.materials.len() - 1
            }),
        };
        let radiance = source.emissive * source.emissive_strength;
        if emissive && radiance.max_element() > 0.0 {
            let world: Vec<DVec3> = primitive.mesh.positions.iter().map(|&p| matrix.transform_point3(p)).collect();
            // A mirroring object transform turns counter-clockwise fronts clockwise.
            let triangles: Vec<[u32; 3]> =
                primitive.mesh.triangles.iter().map(|&[a, b, c]| if mirror { [a, c, b] } else { [a, b, c] }).collect();
            let lights =
                emissive_lights(&world, &triangles, source.emissive, source.emissive_strength).map_err(|e| {
                    src.error(path.span(), &field, format!("glTF `{written}`: emissive {}: {e}", source.label))
                })?;
            parts.lights.extend(lights);
        }
        objects.push(Object { shape: ObjectShape::Mesh(parts.meshes.len()), transform, material });
        parts.meshes.push(primitive.mesh);
    }
    if let Some(e) = &raw.emissive_lights
        && emissive
        && parts.lights.len() == lights_before
    {
        return Err(src.error(
            e.span(),
            format!("{at}.emissive_lights"),
            format!("glTF `{written}` has no emissive triangle (emissiveFactor * emissiveStrength is 0 everywhere)"),
        ));
    }
    Ok(objects)
}
