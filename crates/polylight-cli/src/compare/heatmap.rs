//! The heat-map PNG of `polylight compare`: per-pixel relative error through viridis.

use anyhow::{Context, Result};
use std::path::Path;

/// Viridis (van der Walt and Smith, matplotlib's default map; these nine sRGB stops are
/// viridisLite's `viridis(9)`), perceptually ordered from dark purple to yellow.
const VIRIDIS: [[u8; 3]; 9] = [
    [0x44, 0x01, 0x54],
    [0x47, 0x2d, 0x7b],
    [0x3b, 0x52, 0x8b],
    [0x2c, 0x72, 0x8e],
    [0x21, 0x90, 0x8c],
    [0x27, 0xad, 0x81],
    [0x5d, 0xc8, 0x63],
    [0xaa, 0xdc, 0x32],
    [0xfd, 0xe7, 0x25],
];

/// The sRGB colour of `t` in [0, 1] (clamped), interpolating the stops linearly.
pub fn viridis(t: f64) -> [u8; 3] {
    let x = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    std::array::from_fn(|c| {
        let (lo, hi) = (f64::from(VIRIDIS[i][c]), f64::from(VIRIDIS[i + 1][c]));
        (lo + f * (hi - lo)).round() as u8
    })
}

/// Writes `rel` (row-major, `width` x `height`) as a PNG: 0 is the darkest colour, `max` and
/// above the brightest.
pub fn write(path: &Path, width: usize, height: usize, rel: &[f64], max: f64) -> Result<()> {
    let pixels: Vec<u8> = rel.iter().flat_map(|&r| viridis(r / max)).collect();
    let image = image::RgbImage::from_raw(width as u32, height as u32, pixels).context("heat-map buffer size")?;
    image.save_with_format(path, image::ImageFormat::Png).with_context(|| format!("writing {}", path.display()))
}
