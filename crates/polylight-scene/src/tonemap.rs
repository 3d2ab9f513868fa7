//! The curves of the PNG pipeline ([`crate::image_out`]): Narkowicz's ACES fit and the sRGB
//! OETF, per channel, in f64. [`crate::tonemap_table`] reads the bytes they give from a table.

/// Narkowicz's fit of the ACES filmic curve (2016):
/// `x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)`, clamped to [0, 1]; 0 for negative or NaN
/// input. The curve reaches 1 at `x = 7.24` (`0.08 x^2 = 0.56 x + 0.14`) and the clamp holds it
/// there, so from 8 on the result is 1 directly: the same value, and it stays 1 where `x^2`
/// overflows (`inf / inf` would be NaN, a black pixel, at exposures beyond +380 EV).
#[must_use]
pub fn aces_fitted(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return 0.0;
    }
    if x >= 8.0 {
        return 1.0;
    }
    (x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0)
}

/// The sRGB opto-electronic transfer function (IEC 61966-2-1) of a linear value in [0, 1].
#[must_use]
pub fn srgb_oetf(y: f64) -> f64 {
    if y <= 0.003_130_8 { 12.92 * y } else { 1.055 * y.powf(1.0 / 2.4) - 0.055 }
}
