//! `wgpu-integration --out FILE.png [--width W --height H]`: the scene, tonemapped `x / (1 + x)`, gamma 2.2.

use clap::Parser;

/// Renders a floor and a box lit by a quad light and a tube light (polylight's WGSL modules).
#[derive(Parser)]
struct Args {
    /// The PNG to write.
    #[arg(long, default_value = "wgpu_integration.png")]
    out: std::path::PathBuf,
    /// Width in pixels.
    #[arg(long, default_value_t = 640)]
    width: u32,
    /// Height in pixels.
    #[arg(long, default_value_t = 360)]
    height: u32,
}

fn main() -> anyhow::Result<()> {
    let Args { out, width, height } = Args::parse();
    let pixels = wgpu_integration::render(width, height)?;
    let encode = |x: f32| ((x / (1.0 + x)).powf(1.0 / 2.2) * 255.0 + 0.5) as u8;
    let rgb = pixels.iter().flat_map(|p| [p[0], p[1], p[2]].map(encode)).collect();
    image::RgbImage::from_raw(width, height, rgb).expect("width * height pixels").save(&out)?;
    println!("wrote {} ({width}x{height})", out.display());
    Ok(())
}
