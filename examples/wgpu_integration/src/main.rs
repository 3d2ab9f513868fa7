//! `wgpu-integration --out FILE.png [--width W --height H]`: renders the example scene with
//! wgpu and writes it as a tonemapped PNG. No GPU adapter: an error message and exit code 1.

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
    let args = Args::parse();
    let image = wgpu_integration::render(args.width, args.height)?;
    image.to_rgb8().save(&args.out)?;
    println!("wrote {} ({}x{})", args.out.display(), args.width, args.height);
    Ok(())
}
