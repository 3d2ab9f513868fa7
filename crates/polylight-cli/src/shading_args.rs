//! The shading flags `render` and `view` share: `--table`, `--horizon`, `--specular`.

use anyhow::{Context, Result};
use polylight::{Horizon, LtcTable, ShadingOptions, SpecularMode};
use std::path::PathBuf;

/// How polygon lights meet the surface's horizon (`polylight::Horizon`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum HorizonArg {
    /// Clip each light to the horizon (exact).
    #[default]
    Clip,
    /// The sphere approximation: no clipping, the unclipped vector form factor through the
    /// horizon-clipped cap (Heitz and Hill 2017).
    Sphere,
}

impl From<HorizonArg> for Horizon {
    fn from(h: HorizonArg) -> Self {
        match h {
            HorizonArg::Clip => Horizon::Clip,
            HorizonArg::Sphere => Horizon::SphereApproximation,
        }
    }
}

/// How the specular of polygon lights is shaded (`polylight::SpecularMode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum SpecularArg {
    /// The table alone (split Fresnel, the LTC's lobe): real time, what engines do.
    #[default]
    Table,
    /// Schlick weight and lobe at each light (`SpecularMode::PER_LIGHT`): more accurate; on
    /// the GPU (per_light.wgsl) or the CPU's f64 renderer, exact horizon clipping.
    PerLight,
}

/// `--table`, `--horizon` and `--specular`: a [`ShadingOptions`].
#[derive(clap::Args, Clone, Debug, Default)]
pub struct ShadingArgs {
    /// LTC table file (.pltc, e.g. from `polylight fit`) to shade with instead of the built-in
    /// 64x64 GGX table.
    #[arg(long, value_name = "FILE")]
    table: Option<PathBuf>,
    /// Horizon treatment of polygon lights (both renderers; shape lights keep their own).
    #[arg(long, value_enum, default_value_t = HorizonArg::Clip)]
    horizon: HorizonArg,
    /// Specular of polygon lights: `table` or `per-light` (with --horizon clip and a GGX table;
    /// on the CPU it takes the f64 renderer, not the real-time kernel).
    #[arg(long, value_enum, default_value_t = SpecularArg::Table)]
    specular: SpecularArg,
}

impl ShadingArgs {
    /// The options these flags ask for, or why they cannot shade (an unreadable table, a
    /// per-light mode with the sphere approximation or with another BRDF's table).
    pub fn options(&self) -> Result<ShadingOptions> {
        let horizon = Horizon::from(self.horizon);
        let specular = match self.specular {
            SpecularArg::Table => SpecularMode::TABLE,
            SpecularArg::PerLight => SpecularMode::PER_LIGHT,
        };
        // Refused, not ignored: the sphere approximation has no per-light form.
        anyhow::ensure!(
            specular == SpecularMode::TABLE || horizon == Horizon::Clip,
            "--specular per-light needs --horizon clip (exact clipping)"
        );
        let mut options = ShadingOptions::default().with_horizon(horizon);
        if let Some(path) = &self.table {
            let table =
                LtcTable::read(path).with_context(|| format!("--table {}: cannot use this table", path.display()))?;
            options = options.with_table(table).with_context(|| format!("--table {}", path.display()))?;
        }
        let with_table = |e| match &self.table {
            Some(path) => {
                anyhow::Error::new(e).context(format!("--specular per-light with --table {}", path.display()))
            }
            None => anyhow::Error::new(e),
        };
        options.with_specular(specular).map_err(with_table)
    }
}
