//! `polylight prefilter`: a light's texture (PNG or EXR) prefiltered into the blurred levels
//! the textured-light lookup reads (Heitz et al. 2016, section 5.2), written as one `.pltex`
//! file. Images are read by `polylight_render::image_in` (as scene files' and `polylight eval`'s
//! textures are).

use anyhow::{Context, Result};
use polylight::texture::PrefilteredTexture;
use polylight_render::image_in::read_texture_image;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `polylight prefilter`.
#[derive(clap::Args)]
#[command(after_help = "\
Images: PNG (any bit depth, taken as sRGB-encoded and decoded to linear; alpha ignored) or EXR
(linear R, G, B), told apart by content. v = 0 is the image's top row.

Output (.pltex, little endian): header (magic PLTEXTR\\0, version 1, width, height, levels,
border 0.25, CRC-32), then every level, sharpest first, as f32 RGB rows from the top. Level k
covers the image plus a border of a quarter of its size on each side, at max(1, padded >> k)
texels per side, blurred by a Gaussian normalised over the image: sigma 0 for level 0, then
2^(k-1) / max(width, height) in texture units. Default levels: until sigma >= 2.")]
pub struct PrefilterArgs {
    /// The texture: PNG or EXR.
    image: PathBuf,
    /// Output file [default: IMAGE with the extension .pltex].
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Number of levels, 1 to 32 [default: until the blur is twice the light's size].
    #[arg(long, value_name = "N")]
    levels: Option<usize>,
}

pub fn run(args: &PrefilterArgs) -> Result<ExitCode> {
    let out = args.out.clone().unwrap_or_else(|| args.image.with_extension("pltex"));
    // The output would replace the image it is made from.
    let same = |a: &std::path::Path, b: &std::path::Path| match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    };
    anyhow::ensure!(
        !same(&args.image, &out),
        "--out {} is the input image itself; write the .pltex elsewhere",
        out.display()
    );
    let image = read_texture_image(&args.image)?;
    let levels = args.levels.unwrap_or_else(|| PrefilteredTexture::default_levels(image.width(), image.height()));
    let texture = PrefilteredTexture::with_levels(&image, levels).context("--levels")?;
    texture.write(&out)?;
    eprintln!(
        "wrote {}: {}x{} texels, {} levels (sharpest {}x{} with its border)",
        out.display(),
        image.width(),
        image.height(),
        texture.levels().len(),
        texture.levels()[0].width(),
        texture.levels()[0].height()
    );
    Ok(ExitCode::SUCCESS)
}
