//! Reading image files into linear RGB: PNG (sRGB-encoded) or EXR (linear, with an optional
//! per-pixel variance), told apart by their magic numbers, not by the extension. The one
//! loader of light textures (scene files, `polylight prefilter`, `polylight eval`) and of the
//! images `polylight compare` measures.

use exr::prelude::{FlatSamples, ReadChannels, ReadLayers};
use std::path::{Path, PathBuf};

/// The largest image read, checked from the file's header before anything is decoded: 16384
/// pixels a side and 2^25 pixels (8K UHD, 7680x4320, fits). Decoded to f64 RGB such an image
/// takes 800 MB.
pub const MAX_IMAGE_SIDE: usize = 16384;
/// See [`MAX_IMAGE_SIDE`].
pub const MAX_IMAGE_PIXELS: usize = 1 << 25;
/// The largest light texture, a side: a texture's prefilter and each query's footprint grow
/// with its texels.
pub const MAX_TEXTURE_SIDE: usize = 2048;
/// The largest image file read, in bytes.
pub const MAX_IMAGE_FILE_BYTES: u64 = 1 << 30;

/// Names (lower case) of the channel prefix or layer holding the variance of the mean.
const VARIANCE_NAMES: [&str; 2] = ["var", "variance"];

/// An image in linear RGB, row-major from the top-left pixel, every value finite.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearRgbImage {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Linear R, G, B per pixel.
    pub rgb: Vec<[f64; 3]>,
    /// Per-pixel, per-channel variance of the estimate in `rgb`, where an EXR stores one
    /// (finite, non-negative).
    pub variance: Option<Vec<[f64; 3]>>,
}

/// Why an image file could not be read: the file and what is wrong with it.
#[derive(Debug, thiserror::Error)]
#[error("reading {}: {message}", path.display())]
pub struct ImageReadError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong (without the file name).
    pub message: String,
}

/// Reads a PNG or EXR file ([`read_linear_image`]) as a light texture: linear RGB f32, every
/// texel finite and non-negative (the variance, if any, is dropped).
///
/// Textures larger than [`MAX_TEXTURE_SIDE`] a side are refused before decoding.
pub fn read_texture_image(path: &Path) -> Result<polylight::texture::LinearImage, ImageReadError> {
    let image = read_limited(path, MAX_TEXTURE_SIDE, MAX_TEXTURE_SIDE * MAX_TEXTURE_SIDE, "a light texture")?;
    let texels = image.rgb.iter().map(|p| p.map(|c| c as f32)).collect();
    polylight::texture::LinearImage::new(image.width, image.height, texels)
        .map_err(|e| ImageReadError { path: path.to_owned(), message: e.to_string() })
}

/// Reads an EXR or PNG file, told apart by their magic numbers.
///
/// PNG: any bit depth or colour type, taken as sRGB-encoded (gAMA/iCCP chunks are not honoured)
/// and decoded to linear with the sRGB transfer function ([`srgb_to_linear`]); alpha is ignored.
///
/// EXR: f16/f32/u32 channels in one or more layers, highest resolution level only. Colour:
/// channels `R`, `G`, `B` (any case) without a prefix, else those of the first layer or prefix
/// `P.R`, `P.G`, `P.B` not named as variance. Variance: `var.R`... or `variance.R`..., or `R`,
/// `G`, `B` in a layer named `var` or `variance`. Other channels (alpha) are ignored.
///
/// Non-finite colours and negative or non-finite variances are errors, so statistics computed
/// from the image are always finite.
///
/// Limits, each an error naming it: a regular file (not a pipe or a device) of at most
/// [`MAX_IMAGE_FILE_BYTES`], whose header gives at most [`MAX_IMAGE_SIDE`] pixels a side and
/// [`MAX_IMAGE_PIXELS`] in all (checked before decoding, so a small file cannot claim a huge
/// image).
pub fn read_linear_image(path: &Path) -> Result<LinearRgbImage, ImageReadError> {
    read_limited(path, MAX_IMAGE_SIDE, MAX_IMAGE_PIXELS, "an image")
}

fn read_limited(path: &Path, max_side: usize, max_pixels: usize, what: &str) -> Result<LinearRgbImage, ImageReadError> {
    let read = || -> Result<LinearRgbImage, String> {
        let metadata = std::fs::metadata(path).map_err(|e| e.to_string())?;
        if !metadata.is_file() {
            return Err("not a regular file".to_owned());
        }
        if metadata.len() > MAX_IMAGE_FILE_BYTES {
            return Err(format!(
                "{} bytes, more than the {MAX_IMAGE_FILE_BYTES} an image file may have",
                metadata.len()
            ));
        }
        let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
        let exr = bytes.starts_with(&[0x76, 0x2f, 0x31, 0x01]);
        if !exr && !bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
            return Err("not an EXR or PNG file".to_owned());
        }
        let (width, height) = if exr { exr_dimensions(&bytes)? } else { png_dimensions(&bytes)? };
        if width > max_side || height > max_side || width * height > max_pixels {
            return Err(format!(
                "{width}x{height} pixels, larger than {what} may be ({max_side} a side, {max_pixels} pixels in all)"
            ));
        }
        let image = if exr { read_exr(&bytes)? } else { read_png(&bytes)? };
        check_finite(&image)?;
        Ok(image)
    };
    read().map_err(|message| ImageReadError { path: path.to_owned(), message })
}

/// The PNG's size from its header, nothing decoded.
fn png_dimensions(bytes: &[u8]) -> Result<(usize, usize), String> {
    let reader = image::ImageReader::with_format(std::io::Cursor::new(bytes), image::ImageFormat::Png);
    let (w, h) = reader.into_dimensions().map_err(|e| format!("not a readable PNG: {e}"))?;
    Ok((w as usize, h as usize))
}

/// The EXR's largest layer (its data window) from its headers, nothing decoded.
fn exr_dimensions(bytes: &[u8]) -> Result<(usize, usize), String> {
    let meta = exr::meta::MetaData::read_from_buffered(std::io::Cursor::new(bytes), false)
        .map_err(|e| format!("not a readable EXR: {e}"))?;
    let sizes = meta.headers.iter().map(|h| (h.layer_size.width(), h.layer_size.height()));
    Ok(sizes.fold((0, 0), |(w, h), (lw, lh)| (w.max(lw), h.max(lh))))
}

fn read_png(bytes: &[u8]) -> Result<LinearRgbImage, String> {
    let decoded = image::load_from_memory_with_format(bytes, image::ImageFormat::Png)
        .map_err(|e| format!("not a readable PNG: {e}"))?
        .to_rgb32f();
    let rgb = decoded.pixels().map(|p| p.0.map(|v| srgb_to_linear(f64::from(v)))).collect();
    Ok(LinearRgbImage { width: decoded.width() as usize, height: decoded.height() as usize, rgb, variance: None })
}

/// The sRGB electro-optical transfer function (IEC 61966-2-1), from an encoded value in [0, 1]
/// to linear: `v / 12.92` for `v <= 0.04045`, else `((v + 0.055) / 1.055)^2.4`.
#[must_use]
pub fn srgb_to_linear(v: f64) -> f64 {
    if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }
}

/// The colour (and variance) channels of an EXR by the rules of [`read_linear_image`].
fn read_exr(bytes: &[u8]) -> Result<LinearRgbImage, String> {
    let image = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_buffered(std::io::Cursor::new(bytes))
        .map_err(|e| format!("not a readable EXR: {e}"))?;
    // Every channel by its full lower-case name, `layer.channel` when its layer is named.
    let mut channels = Vec::new();
    for layer in &image.layer_data {
        let layer_name = layer.attributes.layer_name.as_ref().map(|n| n.to_string().to_lowercase());
        for channel in &layer.channel_data.list {
            let name = channel.name.to_string().to_lowercase();
            let full = match &layer_name {
                Some(l) if !name.starts_with(&format!("{l}.")) => format!("{l}.{name}"),
                _ => name,
            };
            channels.push((full, (layer.size.width(), layer.size.height()), &channel.sample_data));
        }
    }
    let find_rgb = |prefix: &str| -> Option<[usize; 3]> {
        let find = |c: &str| channels.iter().position(|(name, ..)| *name == format!("{prefix}{c}"));
        Some([find("r")?, find("g")?, find("b")?])
    };
    let prefixes = channels.iter().filter_map(|(name, ..)| name.rsplit_once('.').map(|(p, _)| format!("{p}.")));
    let colour = std::iter::once(String::new())
        .chain(prefixes.filter(|p| !VARIANCE_NAMES.contains(&p.trim_end_matches('.'))))
        .find_map(|p| find_rgb(&p))
        .ok_or("no R, G, B channels")?;
    let variance = VARIANCE_NAMES.iter().find_map(|v| find_rgb(&format!("{v}.")));

    let (width, height) = channels[colour[0]].1;
    let gather = |indices: [usize; 3]| -> Result<Vec<[f64; 3]>, String> {
        let mut planes = Vec::with_capacity(3);
        for i in indices {
            let (name, size, samples) = &channels[i];
            if *size != (width, height) || samples.len() != width * height {
                return Err(format!(
                    "channel {name} is {}x{} with {} samples, not {width}x{height} like the colour",
                    size.0,
                    size.1,
                    samples.len()
                ));
            }
            planes.push(samples_as_f64(samples));
        }
        Ok((0..width * height).map(|p| [planes[0][p], planes[1][p], planes[2][p]]).collect())
    };
    Ok(LinearRgbImage { width, height, rgb: gather(colour)?, variance: variance.map(gather).transpose()? })
}

fn samples_as_f64(samples: &FlatSamples) -> Vec<f64> {
    match samples {
        // f32 widened directly; the others through f32, which holds f16 exactly.
        FlatSamples::F32(v) => v.iter().map(|&x| f64::from(x)).collect(),
        other => other.values_as_f32().map(f64::from).collect(),
    }
}

fn check_finite(image: &LinearRgbImage) -> Result<(), String> {
    let pixel = |i: usize| (i % image.width, i / image.width);
    if let Some(i) = image.rgb.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
        return Err(format!("pixel {:?} has a non-finite colour {:?}", pixel(i), image.rgb[i]));
    }
    if let Some(var) = &image.variance
        && let Some(i) = var.iter().position(|p| p.iter().any(|v| !(v.is_finite() && *v >= 0.0)))
    {
        return Err(format!("pixel {:?} has a negative or non-finite variance {:?}", pixel(i), var[i]));
    }
    Ok(())
}
