//! Host/shader agreement without a GPU: every WGSL module parses and validates with naga, and
//! every `#[repr(C)]` struct shared with WGSL has the size and field offsets naga gives the
//! WGSL struct of the same role.

use polylight_gpu::gpu_types::{FrameUniform, LightData, MaterialData, ObjectData, ShapeLightData};
use polylight_gpu::shaders::{SHADE_OVERRIDES, SHADE_WGSL, SHAPE_FUNCTIONS_WGSL, VISIBILITY_WGSL};
use std::mem::{offset_of, size_of};

fn module(source: &str, name: &str) -> naga::Module {
    let module =
        naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name} does not validate: {e:?}"));
    module
}

/// `(size, [(member, offset)])` of the WGSL struct `name`.
fn wgsl_layout(module: &naga::Module, name: &str) -> (u32, Vec<(String, u32)>) {
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no WGSL struct {name}"));
    let naga::TypeInner::Struct { members, span } = &ty.inner else { panic!("{name} is not a struct") };
    (*span, members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset)).collect())
}

fn check(module: &naga::Module, name: &str, host_size: usize, host: &[(&str, usize)]) {
    let (size, members) = wgsl_layout(module, name);
    assert_eq!(size as usize, host_size, "{name}: WGSL size {size}, host size {host_size}");
    let host_names: Vec<_> = host.iter().map(|(n, _)| *n).collect();
    let wgsl_names: Vec<_> = members.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(wgsl_names, host_names, "{name}: member lists differ");
    for ((member, wgsl_offset), (_, host_offset)) in members.iter().zip(host) {
        assert_eq!(
            *wgsl_offset as usize, *host_offset,
            "{name}.{member}: WGSL offset {wgsl_offset}, host {host_offset}"
        );
    }
}

/// Parse, validate, and translate to SPIR-V as wgpu's Vulkan backend does: the writer has
/// failure modes of its own that validation does not catch.
#[test]
fn every_wgsl_module_validates_and_translates() {
    for (source, name) in
        [(VISIBILITY_WGSL, "visibility"), (SHADE_WGSL, "shade"), (SHAPE_FUNCTIONS_WGSL, "shape functions")]
    {
        let m = module(source, name);
        let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&m)
            .unwrap();
        // The shade pass's `SHADE_*` overrides (the pipeline variants wgpu compiles), resolved
        // first as wgpu does: all on, all off, and each one alone on and alone off (all 2^11
        // combinations would take minutes; each block is independent of the others).
        let count = SHADE_OVERRIDES.len();
        // The per-light specular switches (per_light.wgsl, false by default) in all four
        // combinations, with every block on.
        let (all, table) = ((1u32 << count) - 1, (false, false));
        let variants: Vec<(u32, (bool, bool))> = if name == "shade" {
            [all, 0]
                .into_iter()
                .chain((0..count).flat_map(|bit| [1 << bit, all & !(1 << bit)]))
                .map(|v| (v, table))
                .chain([(true, false), (false, true), (true, true)].map(|p| (all, p)))
                .collect()
        } else {
            vec![(0, table)]
        };
        for (variant, (per_light_fresnel, per_light_lobe)) in variants {
            let mut constants = naga::back::PipelineConstants::default();
            if name == "shade" {
                for (bit, key) in SHADE_OVERRIDES.into_iter().enumerate() {
                    constants.insert(key.to_owned(), f64::from((variant >> bit) & 1));
                }
                constants.insert("SHADE_PER_LIGHT_FRESNEL".to_owned(), f64::from(u8::from(per_light_fresnel)));
                constants.insert("SHADE_PER_LIGHT_LOBE".to_owned(), f64::from(u8::from(per_light_lobe)));
            }
            let (m, info) = naga::back::pipeline_constants::process_overrides(&m, &info, None, &constants)
                .unwrap_or_else(|e| panic!("{name} variant {variant}: overrides: {e}"));
            let words = naga::back::spv::write_vec(&m, &info, &naga::back::spv::Options::default(), None)
                .unwrap_or_else(|e| panic!("{name} variant {variant}: SPIR-V: {e}"));
            assert!(!words.is_empty(), "{name}: empty SPIR-V");
        }
    }
}

#[test]
fn frame_uniform_matches_wgsl() {
    for (source, name) in [(VISIBILITY_WGSL, "visibility"), (SHADE_WGSL, "shade")] {
        let m = module(source, name);
        check(
            &m,
            "Frame",
            size_of::<FrameUniform>(),
            &[
                ("eye", offset_of!(FrameUniform, eye)),
                ("tan_half_fov", offset_of!(FrameUniform, tan_half_fov)),
                ("forward", offset_of!(FrameUniform, forward)),
                ("width", offset_of!(FrameUniform, width)),
                ("right", offset_of!(FrameUniform, right)),
                ("height", offset_of!(FrameUniform, height)),
                ("up", offset_of!(FrameUniform, up)),
                ("light_count", offset_of!(FrameUniform, light_count)),
                ("convex_lights", offset_of!(FrameUniform, convex_lights)),
                ("plane_end", offset_of!(FrameUniform, plane_end)),
                ("box_end", offset_of!(FrameUniform, box_end)),
                ("sphere_end", offset_of!(FrameUniform, sphere_end)),
                ("mesh_pass", offset_of!(FrameUniform, mesh_pass)),
                ("shape_lights", offset_of!(FrameUniform, shape_lights)),
                ("horizon", offset_of!(FrameUniform, horizon)),
                ("tube_end", offset_of!(FrameUniform, tube_end)),
                ("ellipse_end", offset_of!(FrameUniform, ellipse_end)),
                ("pad0", offset_of!(FrameUniform, pad0)),
                ("pad1", offset_of!(FrameUniform, pad1)),
                ("pad2", offset_of!(FrameUniform, pad2)),
            ],
        );
    }
}

#[test]
fn object_data_matches_wgsl() {
    for (source, name) in [(VISIBILITY_WGSL, "visibility"), (SHADE_WGSL, "shade")] {
        let m = module(source, name);
        // `pad` is the host's explicit tail padding up to WGSL's rounded struct size.
        check(
            &m,
            "Object",
            size_of::<ObjectData>(),
            &[
                ("world_to_local", offset_of!(ObjectData, world_to_local)),
                ("normal_to_world", offset_of!(ObjectData, normal_to_world)),
                ("local_eye", offset_of!(ObjectData, local_eye)),
                ("shape", offset_of!(ObjectData, shape)),
                ("material", offset_of!(ObjectData, material)),
                ("index", offset_of!(ObjectData, index)),
            ],
        );
    }
}

#[test]
fn material_and_light_data_match_wgsl() {
    let m = module(SHADE_WGSL, "shade");
    check(
        &m,
        "Material",
        size_of::<MaterialData>(),
        &[
            ("diffuse", offset_of!(MaterialData, diffuse)),
            ("roughness", offset_of!(MaterialData, roughness)),
            ("f0", offset_of!(MaterialData, f0)),
            ("pad0", offset_of!(MaterialData, pad0)),
        ],
    );
    check(
        &m,
        "Light",
        size_of::<LightData>(),
        &[
            ("radiance", offset_of!(LightData, radiance)),
            ("vertex_count", offset_of!(LightData, vertex_count)),
            ("normal", offset_of!(LightData, normal)),
            ("two_sided", offset_of!(LightData, two_sided)),
            ("centroid", offset_of!(LightData, centroid)),
            ("convex", offset_of!(LightData, convex)),
            ("radius", offset_of!(LightData, radius)),
            ("pad0", offset_of!(LightData, pad0)),
            ("pad1", offset_of!(LightData, pad1)),
            ("pad2", offset_of!(LightData, pad2)),
            ("offsets", offset_of!(LightData, offsets)),
        ],
    );
}

#[test]
fn shape_light_data_matches_wgsl() {
    let m = module(SHADE_WGSL, "shade");
    check(
        &m,
        "ShapeLight",
        size_of::<ShapeLightData>(),
        &[
            ("radiance", offset_of!(ShapeLightData, radiance)),
            ("kind", offset_of!(ShapeLightData, kind)),
            ("a", offset_of!(ShapeLightData, a)),
            ("radius", offset_of!(ShapeLightData, radius)),
            ("b", offset_of!(ShapeLightData, b)),
            ("flags", offset_of!(ShapeLightData, flags)),
            ("c", offset_of!(ShapeLightData, c)),
            ("pad0", offset_of!(ShapeLightData, pad0)),
        ],
    );
}
