//! Reading a glTF 2.0 file (`.gltf` with embedded or external buffers, or `.glb`) into
//! triangle meshes with their node transforms applied, and its metallic-roughness materials.
//!
//! Only what polylight renders is read: the default scene's nodes (or scene 0 when the file
//! names none), their meshes' triangle primitives (`POSITION`, `NORMAL` if present, indices if
//! present) and material factors. Textures, vertex colours, skins, morph targets, cameras and
//! animations are ignored; images are never loaded.

use super::TriangleMesh;
use super::gltf_accessor::{read_indices, read_vec3};
use glam::{DAffine3, DMat3, DMat4, DQuat, DVec3, DVec4};
use std::path::Path;

/// Why a glTF file could not be used.
#[derive(Debug)]
pub(crate) enum GltfError {
    /// Missing or unreadable file, not glTF, invalid JSON or GLB, or a buffer that cannot be
    /// loaded.
    Read(String),
    /// A readable file whose content polylight cannot use (non-triangle primitive, bad accessor,
    /// no triangles, ...).
    Content(String),
}

/// A glTF material's factors (glTF 2.0 spec, section 3.9.2 "Metallic-Roughness Material"),
/// or the spec's default material for primitives without one.
#[derive(Clone, Debug)]
pub(crate) struct GltfMaterial {
    /// What errors and generated names call it: its `name`, or `material[i]`, or `default`.
    pub label: String,
    /// `baseColorFactor` rgb (alpha ignored).
    pub base_color: DVec3,
    /// `roughnessFactor`.
    pub roughness: f64,
    /// `metallicFactor`.
    pub metallic: f64,
    /// `emissiveFactor`.
    pub emissive: DVec3,
    /// `KHR_materials_emissive_strength.emissiveStrength` (1 without the extension).
    pub emissive_strength: f64,
}

/// One triangle primitive of one node, in the glTF scene's space (node transforms applied).
#[derive(Clone, Debug)]
pub(crate) struct GltfPrimitive {
    /// The triangles, counter-clockwise seen from the front (also under mirroring nodes).
    pub mesh: TriangleMesh,
    /// Index into [`GltfFile::materials`].
    pub material: usize,
}

/// A glTF file reduced to what polylight uses.
#[derive(Clone, Debug)]
pub(crate) struct GltfFile {
    /// The materials primitives refer to; the spec's default material is appended last when
    /// some primitive has none.
    pub materials: Vec<GltfMaterial>,
    /// Every triangle primitive of every node of the default scene, in node order (depth first).
    pub primitives: Vec<GltfPrimitive>,
}

/// Reads and checks the glTF file at `path`; external buffers resolve relative to its folder.
///
/// Every check that matters is made here, but the `gltf` crate parses and validates the JSON
/// first; should it still panic on some malformed file, the panic is caught and reported as an
/// unreadable file rather than taking the program down.
pub(crate) fn import(path: &Path) -> Result<GltfFile, GltfError> {
    std::panic::catch_unwind(|| import_unguarded(path)).unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        Err(GltfError::Read(format!("the glTF reader failed on this file: {what}")))
    })
}

fn import_unguarded(path: &Path) -> Result<GltfFile, GltfError> {
    let bytes = std::fs::read(path).map_err(|e| GltfError::Read(e.to_string()))?;
    let read = |e: gltf::Error| GltfError::Read(e.to_string());
    // gltf 1.4 subtracts the 12-byte header from a GLB's declared length unchecked.
    if bytes.starts_with(b"glTF") && bytes.len() >= 12 {
        let length = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if length < 12 {
            return Err(GltfError::Read(format!("GLB header: length {length} is shorter than the 12-byte header")));
        }
    }
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice_without_validation(&bytes).map_err(read)?;
    let json = document.into_json();
    if !json.asset.version.starts_with("2.") {
        return Err(GltfError::Read(format!(
            "asset.version is \"{}\": only glTF 2.x files are read",
            json.asset.version
        )));
    }
    for (i, buffer) in json.buffers.iter().enumerate() {
        if let Some(uri) = buffer.uri.as_deref()
            && !uri.starts_with("data:")
            && !is_contained(uri)
        {
            return Err(GltfError::Read(format!(
                "buffers[{i}].uri `{uri}`: only files in the glTF file's folder or below it are read \
                 (no absolute path, scheme or `..`)"
            )));
        }
    }
    // gltf-json 1.4's validation indexes `accessors` by each POSITION attribute unchecked
    // (mesh.rs, `primitive_validate_hook`): check those indices before it runs.
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = primitive.attributes.get(&gltf::json::validation::Checked::Valid(gltf::Semantic::Positions));
            if let Some(index) = position
                && index.value() >= json.accessors.len()
            {
                return Err(GltfError::Read(format!(
                    "meshes[{m}].primitives[{p}].attributes.POSITION: accessor {} does not exist",
                    index.value()
                )));
            }
        }
    }
    let document = gltf::Document::from_json(json).map_err(read)?;
    let base = path.parent().unwrap_or(Path::new(""));
    let buffers = gltf::import_buffers(&document, Some(base), blob)
        .map_err(|e| GltfError::Read(format!("cannot load buffers: {e}")))?;
    let document = &document;
    let content = GltfError::Content;

    let mut materials = document.materials().map(|m| material(&m)).collect::<Result<Vec<_>, _>>().map_err(content)?;
    let default_material = materials.len();
    let mut uses_default = false;

    let scene = document
        .default_scene()
        .or_else(|| document.scenes().next())
        .ok_or_else(|| GltfError::Content("the file has no scene".into()))?;
    let mut primitives = Vec::new();
    let mut visited = vec![false; document.nodes().len()];
    let mut stack: Vec<(gltf::Node<'_>, DAffine3)> =
        scene.nodes().map(|n| (n, DAffine3::IDENTITY)).collect::<Vec<_>>().into_iter().rev().collect();
    while let Some((node, parent)) = stack.pop() {
        let name = item_name("node", node.index(), node.name());
        // glTF requires the node hierarchy to be a set of disjoint trees (spec 3.5.3); a node
        // reached twice would be a cycle or a shared child.
        if std::mem::replace(&mut visited[node.index()], true) {
            return Err(content(format!("{name} is reached twice: the node hierarchy must be a tree")));
        }
        let world = parent * node_transform(&node).map_err(|e| content(format!("{name}: {e}")))?;
        if let Some(mesh) = node.mesh() {
            let mesh_name = item_name("mesh", mesh.index(), mesh.name());
            for primitive in mesh.primitives() {
                let at = format!("{name} {mesh_name} primitive[{}]", primitive.index());
                let triangles =
                    read_primitive(&primitive, &buffers, world).map_err(|e| content(format!("{at}: {e}")))?;
                let material = primitive.material().index().unwrap_or_else(|| {
                    uses_default = true;
                    default_material
                });
                primitives.push(GltfPrimitive { mesh: triangles, material });
            }
        }
        stack.extend(node.children().map(|c| (c, world)).collect::<Vec<_>>().into_iter().rev());
    }
    if uses_default {
        // glTF 2.0 spec 3.9.6: the default material is white, fully metallic and fully rough.
        materials.push(GltfMaterial {
            label: "default".into(),
            base_color: DVec3::ONE,
            roughness: 1.0,
            metallic: 1.0,
            emissive: DVec3::ZERO,
            emissive_strength: 1.0,
        });
    }
    if primitives.iter().all(|p| p.mesh.triangles.is_empty()) {
        return Err(content("the default scene contains no triangles".into()));
    }
    Ok(GltfFile { materials, primitives })
}

/// `kind[index] "name"`, or `kind[index]` for unnamed items.
fn item_name(kind: &str, index: usize, name: Option<&str>) -> String {
    match name {
        Some(n) => format!("{kind}[{index}] {n:?}"),
        None => format!("{kind}[{index}]"),
    }
}

/// The material factors, checked against the ranges the glTF schema gives them.
fn material(m: &gltf::Material<'_>) -> Result<GltfMaterial, String> {
    let label = m.name().map_or_else(|| format!("material[{}]", m.index().unwrap_or(0)), str::to_owned);
    let at = item_name("material", m.index().unwrap_or(0), m.name());
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, _alpha] = pbr.base_color_factor().map(f64::from);
    let base_color = DVec3::new(r, g, b);
    let unit = |v: f64| (0.0..=1.0).contains(&v);
    if !base_color.to_array().into_iter().all(unit) {
        return Err(format!("{at}: baseColorFactor must be in [0, 1], got {:?}", base_color.to_array()));
    }
    let roughness = f64::from(pbr.roughness_factor());
    let metallic = f64::from(pbr.metallic_factor());
    for (key, v) in [("roughnessFactor", roughness), ("metallicFactor", metallic)] {
        if !unit(v) {
            return Err(format!("{at}: {key} must be in [0, 1], got {v}"));
        }
    }
    let emissive = DVec3::from_array(m.emissive_factor().map(f64::from));
    if !emissive.to_array().into_iter().all(unit) {
        return Err(format!("{at}: emissiveFactor must be in [0, 1], got {:?}", emissive.to_array()));
    }
    let emissive_strength = m.emissive_strength().map_or(1.0, f64::from);
    if !(emissive_strength.is_finite() && emissive_strength >= 0.0) {
        return Err(format!("{at}: KHR_materials_emissive_strength must be finite and >= 0, got {emissive_strength}"));
    }
    Ok(GltfMaterial { label, base_color, roughness, metallic, emissive, emissive_strength })
}

/// The node's local transform (`matrix`, or `T * R * S` from its translation, unit quaternion
/// rotation and scale; glTF 2.0 spec 3.5.2), in f64.
fn node_transform(node: &gltf::Node<'_>) -> Result<DAffine3, String> {
    let matrix = match node.transform() {
        gltf::scene::Transform::Matrix { matrix } => {
            let m = DMat4::from_cols_array_2d(&matrix.map(|c| c.map(f64::from)));
            if m.row(3) != DVec4::W {
                return Err(format!("matrix is not affine: its last row is {:?}", m.row(3).to_array()));
            }
            DAffine3::from_mat4(m)
        }
        gltf::scene::Transform::Decomposed { translation, rotation, scale } => {
            let q = DQuat::from_array(rotation.map(f64::from));
            let length = q.length();
            if !(length.is_finite() && length > 0.0) {
                return Err(format!("rotation {rotation:?} is not a rotation quaternion"));
            }
            DAffine3::from_scale_rotation_translation(
                DVec3::from_array(scale.map(f64::from)),
                q / length,
                DVec3::from_array(translation.map(f64::from)),
            )
        }
    };
    let det = matrix.matrix3.determinant();
    if !(det.is_finite() && matrix.translation.is_finite()) || det == 0.0 {
        return Err("transform is singular or not finite".into());
    }
    Ok(matrix)
}

/// The primitive's triangles with `world` applied: positions by `world`, normals by its
/// inverse transpose; a mirroring `world` (negative determinant) reverses each triangle so it
/// stays counter-clockwise from the front (glTF 2.0 spec 3.7.4 flips the front face there).
fn read_primitive(
    primitive: &gltf::Primitive<'_>,
    buffers: &[gltf::buffer::Data],
    world: DAffine3,
) -> Result<TriangleMesh, String> {
    let mode = primitive.mode();
    if mode != gltf::mesh::Mode::Triangles {
        return Err(format!("mode is {mode:?}; only Triangles (mode 4) is supported"));
    }
    let position = primitive.get(&gltf::Semantic::Positions).ok_or("has no POSITION attribute")?;
    let local = read_vec3(&position, buffers).map_err(|e| format!("POSITION accessor {}: {e}", position.index()))?;
    let n = local.len();
    let indices = match primitive.indices() {
        Some(a) => {
            let indices = read_indices(&a, buffers).map_err(|e| format!("indices accessor {}: {e}", a.index()))?;
            if let Some((k, i)) = indices.iter().enumerate().find(|&(_, &i)| i as usize >= n) {
                return Err(format!("index {k} is {i}, but there are only {n} vertices"));
            }
            indices
        }
        None => (0..u32::try_from(n).map_err(|_| "too many vertices")?).collect(),
    };
    if indices.len() % 3 != 0 {
        return Err(format!("{} indices do not make whole triangles", indices.len()));
    }
    let mirror = world.matrix3.determinant() < 0.0;
    let triangles: Vec<[u32; 3]> =
        indices.chunks_exact(3).map(|t| if mirror { [t[0], t[2], t[1]] } else { [t[0], t[1], t[2]] }).collect();
    let positions: Vec<DVec3> = local.iter().map(|&p| world.transform_point3(p)).collect();
    if let Some(k) = positions.iter().position(|p| !p.is_finite()) {
        return Err(format!("vertex {k} is not finite after the node transforms"));
    }
    // Checked here, before emissive triangles are merged, so that the error says what is wrong.
    let limit = super::MAX_COORDINATE;
    if let Some(k) = positions.iter().position(|p| p.abs().max_element() > limit) {
        return Err(format!(
            "vertex {k} lies at {:?} after the node transforms, beyond the ±{limit:e} a scene may span",
            positions[k].to_array()
        ));
    }
    let normals = match primitive.get(&gltf::Semantic::Normals) {
        Some(a) => {
            let normals = read_vec3(&a, buffers).map_err(|e| format!("NORMAL accessor {}: {e}", a.index()))?;
            if normals.len() != n {
                return Err(format!("NORMAL has {} elements but POSITION has {n}", normals.len()));
            }
            let to_world: DMat3 = world.matrix3.inverse().transpose();
            normals
                .iter()
                .enumerate()
                .map(|(k, &v)| {
                    (to_world * v).try_normalize().ok_or_else(|| format!("NORMAL {k} is zero: {:?}", v.to_array()))
                })
                .collect::<Result<_, _>>()?
        }
        None => TriangleMesh::area_weighted_normals(&positions, &triangles),
    };
    Ok(TriangleMesh { positions, normals, triangles })
}

/// Whether a buffer URI names a file in the glTF file's folder or below: relative, without a
/// scheme or drive, and no `..` segment (percent-encoded or not), so that a file cannot make
/// the importer read `/etc/passwd` or `../secret`.
fn is_contained(uri: &str) -> bool {
    let decoded =
        uri.replace("%2e", ".").replace("%2E", ".").replace("%2f", "/").replace("%2F", "/").replace('\\', "/");
    let relative = !decoded.starts_with('/') && !decoded.contains(':');
    relative && decoded.split('/').all(|segment| segment != "..")
}
