//! Fitting one table cell.

use super::LobeAlbedo;
use super::lobe_samples::{LobeSamples, Power};
use super::nelder_mead::minimize;
use crate::brdf::{Ggx, Lobe};
use crate::table::TableEntry;
use glam::{DMat3, DVec3};

/// The free parameters of `M = R(tilt) [[m11, 0, m13], [0, m22, 0], [0, 0, 1]]`, where
/// `R(tilt)` turns +z to the lobe's average direction tilted by `tilt` radians in the plane of
/// incidence.
///
/// With the tilt free, this covers every `M` of the table's form (`[[a, 0, b], [0, c, 0],
/// [d, 0, e]]` up to scale: a rotation times an upper-triangular block is the QR form of any
/// 2x2 block), all four degrees of freedom the table stores. The 2016 fitter fixes the frame
/// to the average direction and fits three.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LobeParams {
    /// Scale along the lobe frame's X (in the plane of incidence).
    pub m11: f64,
    /// Scale along Y.
    pub m22: f64,
    /// Shear of Z into X.
    pub m13: f64,
    /// Rotation of the frame away from the average direction, radians, about +y.
    pub tilt: f64,
}

impl LobeParams {
    /// The clamped cosine around the average direction (`M = R`).
    pub const COSINE: Self = Self { m11: 1.0, m22: 1.0, m13: 0.0, tilt: 0.0 };

    /// `M` for the lobe whose average direction is `average_direction` (unit, xz-plane).
    #[must_use]
    pub fn m(&self, average_direction: DVec3) -> DMat3 {
        let z = DMat3::from_rotation_y(self.tilt) * average_direction;
        let x = DVec3::new(z.z, 0.0, -z.x);
        let rotation = DMat3::from_cols(x, DVec3::Y, z);
        let shape = DMat3::from_cols(
            DVec3::new(self.m11, 0.0, 0.0),
            DVec3::new(0.0, self.m22, 0.0),
            DVec3::new(self.m13, 0.0, 1.0),
        );
        rotation * shape
    }
}

/// The outcome of fitting one cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellFit {
    /// Fitted parameters.
    pub params: LobeParams,
    /// `M^-1` normalised so its middle element is 1.
    pub m_inv: DMat3,
    /// The albedo terms.
    pub albedo: LobeAlbedo,
    /// The L3 distance at the optimum.
    pub l3_distance: f64,
    /// The L1 distance `∫ |g - D|` at the optimum (in [0, 2]; half of it bounds the relative
    /// error of any light's specular integral).
    pub l1_distance: f64,
    /// Objective evaluations used.
    pub evaluations: usize,
}

impl CellFit {
    /// The table entry.
    #[must_use]
    pub fn entry(&self) -> TableEntry {
        let m = self.m_inv;
        TableEntry {
            m_inv: [m.x_axis.x as f32, m.x_axis.z as f32, m.z_axis.x as f32, m.z_axis.z as f32],
            norm: self.albedo.norm as f32,
            fresnel: self.albedo.fresnel as f32,
        }
    }
}

/// Sample counts and stopping rule of a fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellFitSettings {
    /// VNDF grid per axis for the metric.
    pub brdf_samples_per_axis: usize,
    /// Uniform-sphere grid per axis for the metric.
    pub uniform_samples_per_axis: usize,
    /// Midpoint grid per axis for the albedo terms.
    pub albedo_samples_per_axis: usize,
    /// Relative tolerance of Nelder-Mead.
    pub tolerance: f64,
    /// Most objective evaluations per Nelder-Mead run.
    pub max_evaluations: usize,
}

impl Default for CellFitSettings {
    fn default() -> Self {
        Self {
            brdf_samples_per_axis: 32,
            uniform_samples_per_axis: 16,
            albedo_samples_per_axis: 128,
            tolerance: 1e-7,
            max_evaluations: 800,
        }
    }
}

pub use crate::ltc::horizon_mass;

/// Views more grazing than this (about 70 degrees) fit with twice the metric's directions per
/// axis: with fewer, the stage-2 tilt fits the quadrature error of these thin lobes; elsewhere
/// more directions change nothing. Measured by `polylight-validation`'s `accuracy_cached`
/// example (figures in `docs/accuracy.md`, "Fitter choices").
pub const GRAZING_COS: f64 = 0.34;

/// Below this alpha, and away from grazing (views up to [`TILT_NARROW_COS`]), the tilt stays 0:
/// such narrow lobes are nearly symmetric about their average direction and the tilt only fits
/// quadrature error (`accuracy_cached`; figures in `docs/accuracy.md`).
pub const TILT_ALPHA_MIN: f64 = 0.1;

/// Narrow lobes ([`TILT_ALPHA_MIN`]) get the tilt for views more grazing than this (about 65
/// degrees): late enough that the rows interpolated by views just below 60 degrees keep the
/// untilted fit, early enough to help the 60-80 degree buckets (a threshold at [`GRAZING_COS`]
/// helps them less). Chosen with `polylight-validation`'s `accuracy_cached` example on two
/// config sets (seeds 1 and 2); figures in `docs/accuracy.md`, "Fitter choices".
pub const TILT_NARROW_COS: f64 = 0.42;

/// Fits the LTC of the GGX lobe `alpha` at `cos_theta` (view `(sin, 0, cos)`), starting from
/// `start`, in two stages of Nelder-Mead on `(ln m11, ln m22, m13, tilt)` (scales are positive
/// and span four decades), each restarted once from its result with a smaller simplex (a
/// standard guard against a collapsed simplex):
/// 1. the frame on the lobe's average direction (tilt 0), as in the 2016 fitter;
/// 2. the tilt freed (the table's fourth degree of freedom; except for narrow lobes away from
///    grazing, see [`TILT_ALPHA_MIN`] and [`TILT_NARROW_COS`]), under the constraint that the
///    LTC leaks no more mass below the horizon than stage 1's. Shading clips lights to the
///    horizon, so leaked mass is light lost; unconstrained, an L3 fit trades it for a sharper
///    peak at grazing views, which made polygon integrals worse there.
#[must_use]
pub fn fit_cell(alpha: f64, cos_theta: f64, start: LobeParams, settings: &CellFitSettings) -> CellFit {
    fit_lobe_cell(&Ggx::new(alpha), cos_theta, start, settings)
}

/// [`fit_cell`] for any [`Lobe`]: the same stages, with [`Lobe::albedo`] for the albedo terms,
/// the lobe's own sampler in the metric and [`Lobe::fit_width`] in place of alpha for the
/// tilt rule ([`TILT_ALPHA_MIN`]).
#[must_use]
pub fn fit_lobe_cell<L: Lobe + ?Sized>(
    lobe: &L,
    cos_theta: f64,
    start: LobeParams,
    settings: &CellFitSettings,
) -> CellFit {
    let cos_theta = cos_theta.clamp(crate::table::COS_THETA_MIN, 1.0);
    let view = DVec3::new((1.0 - cos_theta * cos_theta).max(0.0).sqrt(), 0.0, cos_theta);
    let albedo = lobe.albedo(view, settings.albedo_samples_per_axis);
    // Grazing lobes are thin and hug the horizon: twice the directions per axis resolve them.
    let grazing_scale = if cos_theta < GRAZING_COS { 2 } else { 1 };
    let samples = LobeSamples::new(
        lobe,
        view,
        albedo.norm.max(f64::MIN_POSITIVE),
        grazing_scale * settings.brdf_samples_per_axis,
        grazing_scale * settings.uniform_samples_per_axis,
    );
    // At normal incidence the lobe is rotationally symmetric: fit one scale (m22 = m11, no
    // shear, no tilt, frame = identity) so the table's first row is exactly isotropic.
    let isotropic = cos_theta == 1.0;
    let direction = if isotropic { DVec3::Z } else { samples.average_direction() };
    let params_of = |x: &[f64; 4]| {
        if isotropic {
            LobeParams { m11: x[0].exp(), m22: x[0].exp(), m13: 0.0, tilt: 0.0 }
        } else {
            LobeParams { m11: x[0].exp(), m22: x[1].exp(), m13: x[2], tilt: x[3] }
        }
    };
    let objective = |x: &[f64; 4]| samples.distance(params_of(x).m(direction).inverse(), Power::Three);
    let free = if isotropic { 0.0 } else { 1.0 };
    let mut evaluations = 0;
    let mut run = |objective: &dyn Fn(&[f64; 4]) -> f64, mut x: [f64; 4], tilt_step: f64| {
        let mut value = f64::INFINITY;
        for scale in [1.0, 0.2] {
            let step = [0.1, 0.1 * free, 0.05 * free * x[0].exp().max(0.01), tilt_step].map(|s| s * scale);
            let found = minimize(objective, x, step, settings.tolerance, settings.max_evaluations);
            (x, value) = (found.x, found.value);
            evaluations += found.evaluations;
        }
        (x, value)
    };
    let (untilted, untilted_value) = run(&objective, [start.m11.ln(), start.m22.ln(), start.m13, 0.0], 0.0);
    // M^-1 is built once per evaluation and serves both the leak and the distance.
    let leak_of = |m_inv: DMat3| 1.0 - horizon_mass(m_inv);
    let leak_bound = leak_of(params_of(&untilted).m(direction).inverse());
    let constrained = |x: &[f64; 4]| {
        let m_inv = params_of(x).m(direction).inverse();
        if leak_of(m_inv) <= leak_bound { samples.distance(m_inv, Power::Three) } else { f64::INFINITY }
    };
    let tilt_allowed = !isotropic && (lobe.fit_width() >= TILT_ALPHA_MIN || cos_theta < TILT_NARROW_COS);
    let (x, value) = if tilt_allowed { run(&constrained, untilted, 0.05 * free) } else { (untilted, untilted_value) };
    let params = params_of(&x);
    let m_inv = params.m(direction).inverse();
    let m_inv = m_inv * (1.0 / m_inv.y_axis.y);
    CellFit { params, m_inv, albedo, l3_distance: value, l1_distance: samples.distance(m_inv, Power::One), evaluations }
}
