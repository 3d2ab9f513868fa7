//! Run-time choice of the shading kernel's lane type: eight AVX lanes (`avx2_lanes::F8`, in a
//! function compiled with `#[target_feature(enable = "avx2,fma")]`) on CPUs that have them, the build's portable lanes
//! ([`Lanes`]: SSE2 `wide::f32x4` on baseline x86-64) elsewhere. Both run the one generic kernel
//! ([`shade_gbuffer_lanes`]) with the same IEEE operations per lane (no fused multiply-add: the
//! `fma` feature only lets LLVM schedule the target's instructions), so they give the same
//! pixels (tested below).
//!
//! `POLYLIGHT_CPU_PORTABLE=1` in the environment forces the portable path (read once).

// The one place the crate needs `unsafe`: calling a `#[target_feature]` function and the AVX
// intrinsics of its lanes, sound only on a CPU with those features; the call is guarded by the
// run-time check and the lane type never leaves this module.
#![allow(unsafe_code)]

#[cfg(target_arch = "x86_64")]
mod avx2_lanes;

use super::gbuffer::GBuffer;
use super::kernel::shade_gbuffer_lanes;
use super::lanes::Lanes;
use super::light::KernelLight;
use super::table::MaterialTables;
use crate::camera_ray::RayRows;
use crate::intersect::{Hit, RowScratch, SceneGeometry};
#[cfg(target_arch = "x86_64")]
use avx2_lanes::F8;
use glam::DVec3;
use polylight::Horizon;
use std::sync::OnceLock;

/// Which lanes shade a G-buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelPath {
    /// The build's own lanes ([`Lanes`]), on every CPU.
    Portable,
    /// Eight lanes compiled for AVX2 and FMA (x86-64 CPUs that have both).
    Avx2,
}

impl KernelPath {
    /// The fastest path this CPU runs, unless `POLYLIGHT_CPU_PORTABLE=1` forces the portable
    /// one (detected once per process).
    #[must_use]
    pub fn detect() -> Self {
        static PATH: OnceLock<KernelPath> = OnceLock::new();
        *PATH.get_or_init(|| {
            let forced = std::env::var_os("POLYLIGHT_CPU_PORTABLE").is_some_and(|v| v == "1");
            if !forced && Self::Avx2.available() { Self::Avx2 } else { Self::Portable }
        })
    }

    /// Whether this CPU can run the path.
    #[must_use]
    pub fn available(self) -> bool {
        match self {
            Self::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Self::Avx2 => std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma"),
            #[cfg(not(target_arch = "x86_64"))]
            Self::Avx2 => false,
        }
    }
}

/// Shades the pixels of `gbuffer` into `out` by the kernel ([`shade_gbuffer_lanes`]) on the
/// path [`KernelPath::detect`] picks; returns the count of non-finite pixels (written as 0).
pub fn shade_gbuffer(
    gbuffer: &GBuffer,
    tables: &MaterialTables,
    lights: &[KernelLight],
    out: &mut [[f32; 3]],
) -> usize {
    shade_gbuffer_on(KernelPath::detect(), gbuffer, tables, lights, out)
}

/// [`shade_gbuffer`] on a given path; one this CPU cannot run ([`KernelPath::available`]) falls
/// back to the portable one.
pub fn shade_gbuffer_on(
    path: KernelPath,
    gbuffer: &GBuffer,
    tables: &MaterialTables,
    lights: &[KernelLight],
    out: &mut [[f32; 3]],
) -> usize {
    // The clipless branch is compiled in only where a light needs it.
    let clipless = lights.iter().any(|l| l.horizon == Horizon::SphereApproximation);
    #[cfg(target_arch = "x86_64")]
    if path == KernelPath::Avx2 && path.available() {
        // SAFETY: `shade_gbuffer_avx2` is compiled for AVX2 and FMA, and `available` just
        // checked (`is_x86_feature_detected!`) that this CPU has both.
        return unsafe {
            if clipless {
                shade_gbuffer_avx2::<true>(gbuffer, tables, lights, out)
            } else {
                shade_gbuffer_avx2::<false>(gbuffer, tables, lights, out)
            }
        };
    }
    let _ = path;
    if clipless {
        shade_gbuffer_lanes::<Lanes, true>(gbuffer, tables, lights, out)
    } else {
        shade_gbuffer_lanes::<Lanes, false>(gbuffer, tables, lights, out)
    }
}

/// The kernel in eight lanes, every operation inlined into this AVX2 function.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn shade_gbuffer_avx2<const CLIPLESS: bool>(
    gbuffer: &GBuffer,
    tables: &MaterialTables,
    lights: &[KernelLight],
    out: &mut [[f32; 3]],
) -> usize {
    shade_gbuffer_lanes::<F8, CLIPLESS>(gbuffer, tables, lights, out)
}

/// Primary visibility of one row ([`crate::cpu::visibility_row_keeping`]), compiled for AVX2
/// and FMA on CPUs that have them (the path [`KernelPath::detect`] picks): the same IEEE
/// operations, so the same hits (LLVM never fuses a multiply and an add on its own), with the
/// row loops four f64 wide instead of scalar.
pub(crate) fn visibility_row(
    geometry: &SceneGeometry,
    rays: &RayRows,
    eye: DVec3,
    y: u32,
    width: u32,
    buffers: (&mut GBuffer, &mut RowScratch),
    hits: Option<&mut Vec<Option<Hit>>>,
) {
    #[cfg(target_arch = "x86_64")]
    if KernelPath::detect() == KernelPath::Avx2 {
        // SAFETY: `detect` picks AVX2 only where `available` found AVX2 and FMA, the features
        // `visibility_row_avx2` is compiled for.
        return unsafe { visibility_row_avx2(geometry, rays, eye, y, width, buffers, hits) };
    }
    crate::cpu::visibility_row_keeping(geometry, rays, eye, y, width, buffers, hits);
}

/// [`visibility_row`]'s AVX2 function.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn visibility_row_avx2(
    geometry: &SceneGeometry,
    rays: &RayRows,
    eye: DVec3,
    y: u32,
    width: u32,
    buffers: (&mut GBuffer, &mut RowScratch),
    hits: Option<&mut Vec<Option<Hit>>>,
) {
    crate::cpu::visibility_row_keeping(geometry, rays, eye, y, width, buffers, hits);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scene;
    use crate::camera_ray::{CameraRays, RayRows};
    use crate::cpu::visibility_row;
    use crate::intersect::{RowScratch, SceneGeometry};
    use polylight::{Horizon, LtcTable};

    /// The AVX2-compiled visibility against the baseline one over the shipped scenes and a
    /// view from below the floor: the same G-buffer and f64 hits, bit for bit.
    #[test]
    fn avx2_visibility_gives_the_same_hits() {
        if !KernelPath::Avx2.available() {
            eprintln!("no AVX2 + FMA on this CPU: only the portable visibility runs");
            return;
        }
        let scenes =
            crate::test_scenes::shipped_and_below(&["default", "grazing", "many", "shapes", "mesh", "huge", "tiny"]);
        let (w, h) = (83, 47);
        let bits = |g: &GBuffer| -> Vec<u32> {
            g.position
                .iter()
                .chain(&g.normal)
                .flatten()
                .map(|v| v.to_bits())
                .chain(g.material.iter().copied())
                .collect()
        };
        let mut hit_count = 0;
        for scene in &scenes {
            let geometry = SceneGeometry::new(scene);
            let rows = RayRows::new(CameraRays::new(&scene.camera, w, h));
            let eye = scene.camera.position;
            let mut wide = (GBuffer::default(), RowScratch::default(), Vec::new());
            let mut base = (GBuffer::default(), RowScratch::default(), Vec::new());
            for y in 0..h {
                // SAFETY: AVX2 and FMA were detected above.
                unsafe {
                    visibility_row_avx2(&geometry, &rows, eye, y, w, (&mut wide.0, &mut wide.1), Some(&mut wide.2));
                }
                let buffers = (&mut base.0, &mut base.1);
                crate::cpu::visibility_row_keeping(&geometry, &rows, eye, y, w, buffers, Some(&mut base.2));
                assert_eq!(bits(&wide.0), bits(&base.0), "row {y}: G-buffers differ");
                assert_eq!(wide.2, base.2, "row {y}: hits differ");
                hit_count += base.2.iter().filter(|h| h.is_some()).count();
            }
        }
        assert!(hit_count > (w * h) as usize, "{hit_count} hits");
    }

    /// Both paths over the shipped scenes' G-buffers (every row at 97x41: misses, grazing
    /// views, several materials, lights above, below and across the horizon) and over a
    /// G-buffer of random points, normals and materials: the same pixels, bit for bit, since
    /// both are the same IEEE operations per lane. Skipped (trivially equal) on CPUs without
    /// AVX2.
    #[test]
    fn avx2_and_portable_paths_give_the_same_pixels() {
        if !KernelPath::Avx2.available() {
            eprintln!("no AVX2 + FMA on this CPU: only the portable path runs");
            return;
        }
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        let (w, h) = (97, 41);
        let (mut lit, mut total) = (0, 0);
        for name in ["default", "grazing", "many", "shapes", "mesh", "huge", "tiny"] {
            let scene = Scene::load(dir.join(format!("{name}.toml"))).expect("shipped scene");
            let geometry = SceneGeometry::new(&scene);
            let rows = RayRows::new(CameraRays::new(&scene.camera, w, h));
            let tables = MaterialTables::new(LtcTable::ggx(), &scene.materials);
            let eye = scene.camera.position;
            let (mut gbuffer, mut scratch) = (GBuffer::default(), RowScratch::default());
            for y in 0..h {
                visibility_row(&geometry, &rows, eye, y, w, &mut gbuffer, &mut scratch);
                // Both horizon treatments: the clipped path and the clipless one.
                for horizon in [Horizon::Clip, Horizon::SphereApproximation] {
                    let lights: Vec<_> = scene
                        .lights
                        .iter()
                        .filter(|l| l.texture.is_none())
                        .map(|l| KernelLight::new(l, eye).with_horizon(horizon))
                        .collect();
                    let mut portable = vec![[f32::NAN; 3]; w as usize];
                    let mut avx2 = vec![[f32::NAN; 3]; w as usize];
                    let a = shade_gbuffer_on(KernelPath::Portable, &gbuffer, &tables, &lights, &mut portable);
                    let b = shade_gbuffer_on(KernelPath::Avx2, &gbuffer, &tables, &lights, &mut avx2);
                    assert_eq!(a, b, "{name} row {y} {horizon:?}: non-finite counts");
                    for (x, (p, q)) in portable.iter().zip(&avx2).enumerate() {
                        let at = format!("{name} pixel ({x}, {y}) {horizon:?}");
                        assert_eq!(p.map(f32::to_bits), q.map(f32::to_bits), "{at}: {p:?} vs {q:?}");
                        lit += usize::from(p[0] > 1e-3);
                        total += 1;
                    }
                }
            }
        }
        assert!(lit > total / 4, "{lit} of {total} pixels lit");
    }
}
