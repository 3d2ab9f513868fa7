//! The package composes into valid WGSL for a user's shader (WESL's default mangler and
//! stripping, as a user composes it) and without mangling (as polylight-gpu composes it), and
//! the host structs have the size and offsets naga gives their WGSL twins.

use polylight_wgsl::{LightData, ShapeLightData};
use std::mem::{offset_of, size_of};

/// A user's shader: its own bindings, the imports, one call of each light kind's entry point.
const USER_SHADER: &str = r"
import polylight::table::{ltc_lookup, ltc_matrix};
import polylight::polygon::{Light, convex_integrals};
import polylight::frame::frame_to_local;
import polylight::shapes::{ShapeLight, ellipse_light_integrals, sphere_light_integrals, tube_light_integrals};
import polylight::per_light::{light_specular, per_light_lobe};

@group(0) @binding(0) var ltc_table: texture_2d_array<f32>;
@group(0) @binding(1) var ltc_sampler: sampler;
@group(0) @binding(2) var<storage, read> quads: array<Light>;
@group(0) @binding(3) var<storage, read> tubes: array<ShapeLight>;

@fragment
fn fs_main(@location(0) p: vec3<f32>) -> @location(0) vec4<f32> {
    let n = vec3<f32>(0.0, 0.0, 1.0);
    let t1 = vec3<f32>(1.0, 0.0, 0.0);
    let t2 = vec3<f32>(0.0, 1.0, 0.0);
    let entry = ltc_lookup(ltc_table, ltc_sampler, 0.5, 0.7);
    let lobe = per_light_lobe(entry, 0.0625, vec3<f32>(0.7141428, 0.0, 0.7));
    let quad = convex_integrals(quads[0], p, t1, t2, n, entry.m_inv);
    let albedo = vec3<f32>(entry.norm);
    var rgb = quad.diffuse + light_specular(lobe, quad.specular, vec3<f32>(0.04), albedo);
    let m_inv = ltc_matrix(entry.m_inv);
    let to_local = frame_to_local(t1, t2, n);
    let tube = tube_light_integrals(tubes[0], p, to_local, m_inv);
    let disk = ellipse_light_integrals(tubes[1], p, to_local, m_inv);
    let sphere = sphere_light_integrals(tubes[2], p, to_local, m_inv);
    rgb += vec3<f32>(tube.diffuse + tube.specular + disk.specular + sphere.specular);
    return vec4<f32>(rgb, 1.0);
}
";

fn compose(mangle: bool) -> String {
    let dir = std::env::temp_dir().join(format!("polylight-wgsl-compose-{}-{mangle}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("main.wesl"), USER_SHADER).unwrap();
    let mut compiler = polylight_wgsl::compiler(&dir);
    if !mangle {
        compiler.set_mangler(wesl::ManglerKind::None).use_stripping(false);
    }
    let wgsl = compiler.compile(&"package::main".parse().unwrap()).unwrap_or_else(|e| panic!("{e}")).to_string();
    std::fs::remove_dir_all(&dir).ok();
    wgsl
}

fn module(source: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
        .validate(&module)
        .unwrap_or_else(|e| panic!("does not validate: {e:?}"));
    module
}

/// `(size, [(member, offset)])` of the WGSL struct whose name ends with `name` (mangled or
/// not).
fn layout(module: &naga::Module, name: &str) -> (usize, Vec<(String, usize)>) {
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref().is_some_and(|n| n == name || n.ends_with(&format!("_{name}"))))
        .unwrap_or_else(|| panic!("no WGSL struct {name}"));
    let naga::TypeInner::Struct { members, span } = &ty.inner else { panic!("{name} is not a struct") };
    (*span as usize, members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset as usize)).collect())
}

fn check(module: &naga::Module, name: &str, size: usize, host: &[(&str, usize)]) {
    let (wgsl_size, members) = layout(module, name);
    assert_eq!(wgsl_size, size, "{name}: WGSL size {wgsl_size}, host {size}");
    assert_eq!(members, host.iter().map(|(n, o)| ((*n).to_owned(), *o)).collect::<Vec<_>>(), "{name}");
}

#[test]
fn a_user_shader_composes_and_validates_both_ways() {
    for mangle in [true, false] {
        let m = module(&compose(mangle));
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
}

/// Every module, each of its functions imported, composes without mangling into valid WGSL
/// (WESL leaves a name that no import declares as it is, so a missing import would only show
/// in the output).
#[test]
fn every_module_composes_alone() {
    for (name, source) in polylight_wgsl::modules::MODULES {
        let functions: Vec<&str> =
            source.lines().filter_map(|l| l.strip_prefix("fn ").and_then(|f| f.split('(').next())).collect();
        assert!(!functions.is_empty(), "{name}: no functions");
        let dir = std::env::temp_dir().join(format!("polylight-wgsl-module-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("main.wesl"), format!("import polylight::{name}::{{{}}};\n", functions.join(", ")))
            .unwrap();
        let mut compiler = polylight_wgsl::compiler(&dir);
        compiler.set_mangler(wesl::ManglerKind::None).use_stripping(false);
        let wgsl =
            compiler.compile(&"package::main".parse().unwrap()).unwrap_or_else(|e| panic!("{name}: {e}")).to_string();
        std::fs::remove_dir_all(&dir).ok();
        for f in &functions {
            assert!(wgsl.contains(&format!("fn {f}(")), "{name}: {f} missing from the output");
        }
        module(&wgsl);
    }
}
