//! Shared by the GPU tests: open the renderer or skip.

use glam::DVec3;
use polylight_gpu::{GpuError, GpuRenderer};

/// The renderer, or `None` (with a message) when there is no adapter, unless
/// `POLYLIGHT_REQUIRE_GPU=1`, which turns the skip into a failure. Any other error fails.
pub fn renderer(test: &str) -> Option<GpuRenderer> {
    match GpuRenderer::new() {
        Ok(r) => Some(r),
        Err(GpuError::NoAdapter(why)) => {
            assert!(
                std::env::var("POLYLIGHT_REQUIRE_GPU").as_deref() != Ok("1"),
                "{test}: POLYLIGHT_REQUIRE_GPU=1 but there is no GPU adapter ({why})"
            );
            eprintln!("{test}: skipped, no GPU adapter ({why})");
            None
        }
        Err(e) => panic!("{test}: {e}"),
    }
}

/// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators", 2014):
/// a fixed, dependency-free sequence so every run tests the same cases. Not every test binary
/// that includes this module draws random cases, hence the `allow`.
#[allow(dead_code)]
pub struct Rng(pub u64);

#[allow(dead_code)]
impl Rng {
    /// Uniform in [0, 1).
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }

    /// A uniform unit vector (Archimedes: z uniform in [-1, 1], the azimuth uniform).
    pub fn direction(&mut self) -> DVec3 {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f64::consts::TAU);
        let s = (1.0 - z * z).sqrt();
        DVec3::new(s * phi.cos(), s * phi.sin(), z)
    }

    /// A direction whose z is at least -0.5: most shapes above or straddling the horizon.
    pub fn upper_direction(&mut self) -> DVec3 {
        loop {
            let d = self.direction();
            if d.z > -0.5 {
                return d;
            }
        }
    }

    /// A unit vector by rejection from the cube (uniform on the sphere; the sequence the
    /// texture test's cases were tuned with).
    pub fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(self.range(-1.0, 1.0), self.range(-1.0, 1.0), self.range(-1.0, 1.0));
            if (1e-2..=1.0).contains(&v.length_squared()) {
                return v.normalize();
            }
        }
    }
}
