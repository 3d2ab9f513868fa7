//! The README's example (`cargo test` compiles it; `cargo run -p polylight --example readme`
//! runs it).

use glam::DVec3;
use polylight::{LtcTable, Polygon, ShadingFrame, Sides, SpecularMode};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let frame = ShadingFrame::new(DVec3::Z, DVec3::new(1.0, 0.0, 1.0))?; // surface normal, toward the eye
    let quad = [[-1.0, -1.0, 2.0], [-1.0, 1.0, 2.0], [1.0, 1.0, 2.0], [1.0, -1.0, 2.0]]; // relative to the point
    let local: Vec<DVec3> = quad.iter().map(|p| frame.to_local(DVec3::from_array(*p))).collect();
    let light = Polygon::new(&local)?; // 3..16 vertices, planar, simple
    let (alpha, f0, view) = (0.5 * 0.5, 0.04, frame.local_view()); // alpha = roughness^2
    let s = polylight::shade(LtcTable::ggx(), alpha, f0, view, &light, Sides::Two);
    let per_light =
        polylight::specular_with(LtcTable::ggx(), alpha, f0, view, &light, Sides::Two, SpecularMode::PER_LIGHT);
    println!("specular {} (per light {per_light}), diffuse {}", s.specular, s.diffuse);
    Ok(())
}
