//! `shaders/present.wgsl` through naga as wgpu compiles it: parsed, validated, its pipeline
//! constants resolved for every pipeline the presenter builds (three modes, with and without
//! the OETF), and translated to SPIR-V; and its uniform laid out as `PresentUniform`.

use polylight_viewer::present::PresentUniform;

#[test]
fn every_present_pipeline_validates_and_translates() {
    let source = polylight_viewer::present_shader::present_wgsl();
    let module = naga::front::wgsl::parse_str(&source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
    let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
        .validate(&module)
        .expect("present.wgsl validates");
    for mode in 0..3u32 {
        for oetf in [0.0, 1.0] {
            let mut constants = naga::back::PipelineConstants::default();
            constants.insert("MODE".to_owned(), f64::from(mode));
            constants.insert("APPLY_OETF".to_owned(), oetf);
            let (m, info) = naga::back::pipeline_constants::process_overrides(&module, &info, None, &constants)
                .unwrap_or_else(|e| panic!("mode {mode}, oetf {oetf}: {e}"));
            let words = naga::back::spv::write_vec(&m, &info, &naga::back::spv::Options::default(), None)
                .unwrap_or_else(|e| panic!("mode {mode}, oetf {oetf}: SPIR-V: {e}"));
            assert!(!words.is_empty());
        }
    }
}

#[test]
fn params_match_the_shader_uniform() {
    let module =
        naga::front::wgsl::parse_str(&polylight_viewer::present_shader::present_wgsl()).expect("present.wgsl parses");
    let ty = module.types.iter().find(|(_, t)| t.name.as_deref() == Some("Params")).expect("struct Params").1;
    let naga::TypeInner::Struct { members, span } = &ty.inner else { panic!("Params is not a struct") };
    assert_eq!(*span as usize, size_of::<PresentUniform>(), "Params size");
    let offsets: Vec<(String, u32)> = members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset)).collect();
    let host = [
        ("exposure", std::mem::offset_of!(PresentUniform, exposure)),
        ("heat_max", std::mem::offset_of!(PresentUniform, heat_max)),
        ("eps", std::mem::offset_of!(PresentUniform, eps)),
    ];
    for (name, offset) in host {
        let wgsl = offsets.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("no field {name} in Params"));
        assert_eq!(wgsl.1 as usize, offset, "offset of {name}");
    }
}

#[test]
fn the_difference_modes_viridis_stops_are_the_rust_ones_exactly() {
    let wgsl = polylight_viewer::present_shader::viridis_wgsl();
    let stops: Vec<[f64; 3]> = wgsl
        .lines()
        .filter_map(|l| l.trim().strip_prefix("vec3<f32>(")?.strip_suffix("),"))
        .map(|v| {
            let c: Vec<f64> = v.split(", ").map(|x| x.parse().unwrap_or(f64::NAN)).collect();
            [c[0], c[1], c[2]]
        })
        .collect();
    assert_eq!(stops, polylight::viridis::STOPS);
    let own = include_str!("../shaders/present.wgsl").lines().any(|l| l.trim_start().starts_with("fn viridis"));
    assert!(!own, "present.wgsl defines its own viridis");
}
