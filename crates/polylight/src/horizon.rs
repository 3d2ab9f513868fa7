//! Clipless horizon handling: the sphere approximation.
//!
//! Clipping a polygon to the horizon costs branches and vertices. Heitz and Hill ("Real-Time
//! Line- and Disk-Light Shading with Linearly Transformed Cosines", SIGGRAPH 2017 course) skip
//! it: the unclipped polygon's vector form factor `F` (Heitz et al. 2016, eq. 11) is the vector
//! form factor of a spherical cap too, with `|F| = sin^2 sigma` (sigma the cap's half-angle)
//! pointing at the cap's centre, at `cos theta = F.z / |F|` from the normal. The horizon-clipped
//! form factor of that cap has a closed form ([`clipped_cap_form_factor`]), and stands in for
//! the clipped polygon's. It is exact for caps, and for polygons that lie wholly above the horizon
//! with their equivalent cap (then both are `F.z`); otherwise it approximates, and can light a point
//! from a polygon just below its horizon (both measured in `tests/horizon.rs`).
//!
//! [`SphereTable`] tabulates `clipped / |F|` over `(F.z / |F| * 0.5 + 0.5, |F|)`, the layout the
//! 2016 tables' fourth channel of their second texture uses, so a shader does one bilinear fetch.

use crate::polygon::{Polygon, Sides, vector_form_factor_of};
use glam::{DMat3, DVec3};
use std::f64::consts::{FRAC_PI_2, PI};

/// `(1/pi) ∫_cap max(0, w.z) dw` for a spherical cap of half-angle `sigma` (given as
/// `sin^2 sigma` in `[0, 1]`) whose centre is at `cos theta` from the normal.
///
/// Closed form of Snyder ("Area Light Sources for Real-Time Graphics", Microsoft Research
/// MSR-TR-96-11, 1996), in the form of Lagarde and de Rousiers ("Moving Frostbite to Physically
/// Based Rendering", SIGGRAPH 2014 course, listing 7): with `x = sqrt(1/sin^2 sigma - 1)` and
/// `y = -x cot theta`, for a cap straddling the horizon
/// `pi E = sin^2 sigma (cos theta acos y - x sin theta sqrt(1 - y^2)) + atan(sin theta sqrt(1 - y^2) / x)`;
/// a cap wholly above gives `sin^2 sigma cos theta`, one wholly below 0. Inputs are clamped to
/// their ranges; the result is finite and in `[0, 1]`.
#[must_use]
pub fn clipped_cap_form_factor(cos_theta: f64, sin2_sigma: f64) -> f64 {
    let cos_theta = if cos_theta.is_nan() { 0.0 } else { cos_theta.clamp(-1.0, 1.0) };
    let sin2_sigma = if sin2_sigma.is_nan() { 0.0 } else { sin2_sigma.clamp(0.0, 1.0) };
    if cos_theta * cos_theta >= sin2_sigma {
        return sin2_sigma * cos_theta.max(0.0);
    }
    // Here sin theta > sin sigma >= 0 and sigma > 0.
    let sin_theta = (1.0 - cos_theta * cos_theta).sqrt();
    let energy = if sin2_sigma >= 1.0 {
        // The hemisphere cap (x = 0): the limit of the general form.
        cos_theta * FRAC_PI_2 + FRAC_PI_2
    } else {
        let x = (1.0 / sin2_sigma - 1.0).sqrt();
        let y = (-x * cos_theta / sin_theta).clamp(-1.0, 1.0);
        let s = sin_theta * (1.0 - y * y).sqrt();
        (cos_theta * y.acos() - x * s) * sin2_sigma + (s / x).atan()
    };
    (energy / PI).clamp(0.0, 1.0)
}

/// The sphere approximation of the horizon-clipped form factor from an unclipped vector form
/// factor `f` that points toward the light: `clipped_cap_form_factor(f.z / |f|, |f|)`.
#[must_use]
pub fn sphere_form_factor(f: DVec3) -> f64 {
    let len = f.length();
    if !(len.is_finite() && len > 0.0) {
        return 0.0;
    }
    clipped_cap_form_factor(f.z / len, len.min(1.0))
}

/// The LTC integral of `polygon` under `m_inv` with the sphere approximation instead of
/// clipping: the transformed, unclipped polygon's vector form factor, oriented toward the
/// light, through [`sphere_form_factor`]. One-sided lights seen from behind give 0.
#[must_use]
pub fn transformed_sphere_form_factor(polygon: &Polygon, sides: Sides, m_inv: DMat3) -> f64 {
    let Some(f) = vector_form_factor_of(polygon, sides, m_inv) else { return 0.0 };
    sphere_form_factor(f)
}

/// `clipped_cap_form_factor(z, len) / len` tabulated over `u = z * 0.5 + 0.5`, `v = len`, cell
/// `(i, j)` at `u = i / (size - 1)`, `v = j / (size - 1)`, index `i + j * size`, with the
/// `len = 0` row at its limit `max(z, 0)`.
#[derive(Clone, Debug, PartialEq)]
pub struct SphereTable {
    size: usize,
    cells: Vec<f32>,
}

impl SphereTable {
    /// Computes the table in closed form; `size` is clamped to at least 2.
    #[must_use]
    pub fn new(size: usize) -> Self {
        let size = size.max(2);
        let last = (size - 1) as f64;
        let mut cells = Vec::with_capacity(size * size);
        for j in 0..size {
            let len = j as f64 / last;
            for i in 0..size {
                let z = 2.0 * i as f64 / last - 1.0;
                let scale = if len > 0.0 { clipped_cap_form_factor(z, len) / len } else { z.max(0.0) };
                cells.push(scale as f32);
            }
        }
        Self { size, cells }
    }

    /// Cells per side.
    #[must_use]
    pub fn size(&self) -> usize {
        self.size
    }

    /// The cells, index `i + j * size`.
    #[must_use]
    pub fn cells(&self) -> &[f32] {
        &self.cells
    }

    /// Bilinear lookup as a clamp-to-edge linear sampler does it at
    /// `uv = (z * 0.5 + 0.5, len) * (size - 1) / size + 0.5 / size`, times `len`: the sphere
    /// approximation of the clipped form factor from the table.
    #[must_use]
    pub fn form_factor(&self, f: DVec3) -> f64 {
        let len = f.length();
        if !(len.is_finite() && len > 0.0) {
            return 0.0;
        }
        let len = len.min(1.0);
        let u = (f.z / len).clamp(-1.0, 1.0) * 0.5 + 0.5;
        let last = (self.size - 1) as f64;
        let (x, y) = (u * last, len * last);
        let (x0, y0) = (x.floor().min(last - 1.0), y.floor().min(last - 1.0));
        let (fx, fy) = (x - x0, y - y0);
        let at = |i: f64, j: f64| f64::from(self.cells[i as usize + j as usize * self.size]);
        let top = at(x0, y0) + (at(x0 + 1.0, y0) - at(x0, y0)) * fx;
        let bottom = at(x0, y0 + 1.0) + (at(x0 + 1.0, y0 + 1.0) - at(x0, y0 + 1.0)) * fx;
        len * (top + (bottom - top) * fy)
    }
}
