//! `ShadingOptions`: the default is the shipped table with exact clipping and the table's
//! specular; any table can replace it; a per-light mode with another BRDF's table is refused.

use polylight::brdf::{BrdfKind, TableBrdf};
use polylight::{Horizon, LtcTable, ShadingOptions, ShadingOptionsError, SpecularMode};
use std::sync::Arc;

#[test]
fn the_default_is_the_shipped_table_clipped_with_the_tables_specular() {
    let options = ShadingOptions::default();
    assert_eq!(options.table(), LtcTable::ggx());
    assert_eq!(options.horizon(), Horizon::Clip);
    assert_eq!(options.specular(), SpecularMode::TABLE);
    assert_eq!(options.polygon_specular(), SpecularMode::TABLE);
    // Defaults share one copy of the table.
    assert!(Arc::ptr_eq(options.shared_table(), ShadingOptions::default().shared_table()));
}

#[test]
fn any_table_replaces_the_shipped_one() {
    let table = LtcTable::ggx().resampled(32).unwrap();
    let options = ShadingOptions::default().with_table(table.clone()).unwrap();
    assert_eq!(options.table(), &table);
    assert_eq!(options.table().size(), 32);
    assert_ne!(options, ShadingOptions::default());
    // Per light with a GGX table of any size is fine.
    let per_light = options.with_specular(SpecularMode::PER_LIGHT).unwrap();
    assert_eq!(per_light.specular(), SpecularMode::PER_LIGHT);
    assert_eq!(per_light.polygon_specular(), SpecularMode::PER_LIGHT);
}

#[test]
fn the_sphere_approximation_shades_polygons_with_the_tables_specular() {
    let options = ShadingOptions::default()
        .with_specular(SpecularMode::PER_LIGHT)
        .unwrap()
        .with_horizon(Horizon::SphereApproximation);
    assert_eq!(options.specular(), SpecularMode::PER_LIGHT, "the mode asked for is kept");
    assert_eq!(options.polygon_specular(), SpecularMode::TABLE);
}

#[test]
fn per_light_modes_need_a_ggx_table() {
    let beckmann = LtcTable::ggx().clone().with_brdf(TableBrdf::Builtin(BrdfKind::Beckmann));
    // The table's specular works with any BRDF's table.
    let options = ShadingOptions::default().with_table(beckmann.clone()).unwrap();
    for mode in [SpecularMode::PER_LIGHT, SpecularMode::PER_LIGHT_FRESNEL, SpecularMode::PER_LIGHT_LOBE] {
        let err = options.clone().with_specular(mode).unwrap_err();
        assert_eq!(err, ShadingOptionsError::PerLightNeedsGgx { mode, brdf: beckmann.brdf() });
        let message = err.to_string();
        assert!(message.contains("beckmann") && message.contains(mode.name()), "{message}");
    }
    // Either order of the calls is checked.
    let per_light = ShadingOptions::default().with_specular(SpecularMode::PER_LIGHT).unwrap();
    assert!(per_light.with_table(beckmann).is_err());
}
