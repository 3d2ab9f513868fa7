//! [`ShadingOptions`]: how every renderer shades, in one value.
//!
//! The CPU renderer (`polylight_render::render_cpu`), the GPU renderer
//! (`polylight_gpu::GpuRenderer::set_shading`), the viewer and `polylight eval` all take it, so
//! a table fitted by `polylight fit` (or loaded with [`LtcTable::read`]) shades the same way on
//! every path.

use crate::brdf::{BrdfKind, TableBrdf};
use crate::per_light::SpecularMode;
use crate::shade::Horizon;
use crate::table::LtcTable;
use std::sync::{Arc, OnceLock};

/// How polygonal lights are shaded: the LTC table, the horizon treatment and the specular
/// mode. The default is the shipped GGX table, exact horizon clipping and the table's Fresnel
/// split ([`SpecularMode::TABLE`]): what an engine reading our tables computes.
///
/// Built by [`ShadingOptions::default`] and the `with_*` methods, which refuse combinations
/// that would give a silently wrong image (a per-light mode needs a GGX table: it evaluates
/// the GGX lobe at each light). More options (shadows, many-light control) will join these
/// fields, so the struct is not built by a literal outside this crate.
///
/// The sphere approximation has no per-light form: with [`Horizon::SphereApproximation`] the
/// polygon lights shade with the table's split whatever [`Self::specular`] says, on every
/// renderer.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct ShadingOptions {
    table: Arc<LtcTable>,
    horizon: Horizon,
    specular: SpecularMode,
}

/// A [`ShadingOptions`] combination that cannot shade correctly.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ShadingOptionsError {
    /// Per-light specular evaluates the GGX lobe at each light; the table is another BRDF's.
    #[error(
        "specular mode {mode} evaluates the GGX lobe per light, but the table is fitted to {brdf}; \
         use the table's specular (`table`) with this table"
    )]
    PerLightNeedsGgx {
        /// The specular mode asked for.
        mode: SpecularMode,
        /// The table's BRDF.
        brdf: TableBrdf,
    },
}

impl Default for ShadingOptions {
    fn default() -> Self {
        static SHIPPED: OnceLock<Arc<LtcTable>> = OnceLock::new();
        let table = SHIPPED.get_or_init(|| Arc::new(LtcTable::ggx().clone())).clone();
        Self { table, horizon: Horizon::Clip, specular: SpecularMode::TABLE }
    }
}

impl ShadingOptions {
    /// These options with `table` (any size, any fitted BRDF) in place of the current one.
    pub fn with_table(self, table: impl Into<Arc<LtcTable>>) -> Result<Self, ShadingOptionsError> {
        Self { table: table.into(), ..self }.checked()
    }

    /// These options with the horizon treatment `horizon`.
    #[must_use]
    pub fn with_horizon(self, horizon: Horizon) -> Self {
        Self { horizon, ..self }
    }

    /// These options with the specular mode `specular`.
    pub fn with_specular(self, specular: SpecularMode) -> Result<Self, ShadingOptionsError> {
        Self { specular, ..self }.checked()
    }

    /// The LTC table every lookup reads.
    #[must_use]
    pub fn table(&self) -> &LtcTable {
        &self.table
    }

    /// The table, shared (renderers that keep it, e.g. for an upload, clone this).
    #[must_use]
    pub fn shared_table(&self) -> &Arc<LtcTable> {
        &self.table
    }

    /// How polygon lights meet the horizon.
    #[must_use]
    pub fn horizon(&self) -> Horizon {
        self.horizon
    }

    /// The specular mode asked for (see the type's docs for the sphere approximation).
    #[must_use]
    pub fn specular(&self) -> SpecularMode {
        self.specular
    }

    /// The specular mode polygon lights are shaded in: [`Self::specular`], or
    /// [`SpecularMode::TABLE`] under the sphere approximation.
    #[must_use]
    pub fn polygon_specular(&self) -> SpecularMode {
        match self.horizon {
            Horizon::Clip => self.specular,
            Horizon::SphereApproximation => SpecularMode::TABLE,
        }
    }

    fn checked(self) -> Result<Self, ShadingOptionsError> {
        let brdf = self.table.brdf();
        if self.specular != SpecularMode::TABLE && brdf.kind() != Some(BrdfKind::Ggx) {
            return Err(ShadingOptionsError::PerLightNeedsGgx { mode: self.specular, brdf });
        }
        Ok(self)
    }
}
