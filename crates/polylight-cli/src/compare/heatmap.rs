//! The heat-map PNG of `polylight compare`: per-pixel relative error through viridis
//! ([`polylight::viridis`]).

use anyhow::{Context, Result};
use polylight::viridis::viridis;
use std::path::Path;

/// Writes `rel` (row-major, `width` x `height`) as a PNG: 0 is the darkest colour, `max` and
/// above the brightest.
pub fn write(path: &Path, width: usize, height: usize, rel: &[f64], max: f64) -> Result<()> {
    let pixels: Vec<u8> = rel.iter().flat_map(|&r| viridis(r / max)).collect();
    let image = image::RgbImage::from_raw(width as u32, height as u32, pixels).context("heat-map buffer size")?;
    image.save_with_format(path, image::ImageFormat::Png).with_context(|| format!("writing {}", path.display()))
}
