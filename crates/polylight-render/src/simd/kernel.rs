//! The shading kernel: a chunk of G-buffer pixels at a time (`Lane::N`), every light, specular and diffuse.
//!
//! Per chunk of pixels: the local frame `(T1, T2, N)` of `polylight::ShadingFrame` and one
//! table lookup per pixel; then per light, the vertices relative to each pixel in its local
//! frame, the side test, and the two contour integrals of `cpu::shade_point`:
//! - diffuse: the light clipped to `z >= 0`, its form factor;
//! - specular: the light clipped to the true horizon, transformed by `M^-1`, clipped again,
//!   its form factor (Heitz et al. 2016, eq. 10, with the horizon clip of
//!   `polylight::polygon::transformed_form_factor(.., clip_horizon_first = true)`);
//! - or, for a light marked with the sphere approximation, both unclipped vector form factors
//!   through the clipped cap ([`super::clipless`]).
//!
//! Lanes never branch: the branches are on whole chunks (no lane needs clipping, no lane sees
//! the light), which is the common case, so it is also the fast one.

use super::clip::{EdgeSum, HorizonClip, LtcClipSum, SegmentSink, Tee};
use super::clipless::sphere_integrals;
use super::edge::edge_z;
use super::gbuffer::{GBuffer, MISS};
use super::lanes::{Lane, MAX_LANES, V3, not};
use super::light::KernelLight;
use super::table::MaterialTables;
use polylight::Horizon;
use polylight::polygon::MAX_VERTICES;

/// Shades the pixels of `gbuffer` into `out` with the lane type `L` (radiance toward the eye,
/// linear RGB; misses and views at or below the horizon are black, as in `cpu::shade_point`).
/// Non-finite results are written as 0 and counted; returns the count. `out` holds at least
/// `gbuffer.len()` pixels; `gbuffer` is padded to whole chunks ([`GBuffer::reset`]). Inlined so that the
/// caller's target features apply (the AVX2 path of [`super::dispatch`]).
///
/// `CLIPLESS` compiles in the sphere approximation for lights that ask for it
/// ([`KernelLight::horizon`]); without it every light is clipped, and the exact path's code is
/// what it was (the clipless branch in the light loop cost the exact frame 4%).
#[inline(always)]
pub fn shade_gbuffer_lanes<L: Lane, const CLIPLESS: bool>(
    gbuffer: &GBuffer,
    tables: &MaterialTables,
    lights: &[KernelLight],
    out: &mut [[f32; 3]],
) -> usize {
    let mut non_finite = 0;
    let len = gbuffer.len().min(out.len());
    if lights.is_empty() {
        // Nothing lights the scene: every pixel is black (what the chunks would compute).
        out[..len].fill([0.0; 3]);
        return 0;
    }
    let [px, py, pz] = &gbuffer.position;
    let [nx, ny, nz] = &gbuffer.normal;
    for start in (0..len).step_by(L::N) {
        let end = start + L::N;
        let p = V3 { x: L::load(&px[start..end]), y: L::load(&py[start..end]), z: L::load(&pz[start..end]) };
        let n = V3 { x: L::load(&nx[start..end]), y: L::load(&ny[start..end]), z: L::load(&nz[start..end]) };
        let material = &gbuffer.material[start..start + L::N];
        let rgb = shade_chunk::<L, CLIPLESS>(p, n, material, tables, lights);
        let finite = (rgb[0].is_finite() & rgb[1].is_finite() & rgb[2].is_finite()).to_bitmask();
        let rgb = [rgb[0].to_lanes(), rgb[1].to_lanes(), rgb[2].to_lanes()];
        let pixels = &mut out[start..len.min(start + L::N)];
        if finite == (1 << L::N) - 1 {
            // The common case: a chunk of finite pixels, interleaved without branches.
            for (l, pixel) in pixels.iter_mut().enumerate() {
                *pixel = [rgb[0][l], rgb[1][l], rgb[2][l]];
            }
            continue;
        }
        for (l, pixel) in pixels.iter_mut().enumerate() {
            if finite & (1 << l) != 0 {
                *pixel = [rgb[0][l], rgb[1][l], rgb[2][l]];
            } else {
                *pixel = [0.0; 3];
                non_finite += 1;
            }
        }
    }
    non_finite
}

/// `n.any_orthonormal_vector()` as glam computes it (Duff et al., "Building an Orthonormal
/// Basis, Revisited", JCGT 2017): the tangent at exactly normal incidence.
#[inline(always)]
fn any_orthonormal<L: Lane>(n: V3<L>) -> V3<L> {
    let sign = L::ONE.copysign(n.z);
    let a = -L::ONE / (sign + n.z);
    let b = n.x * n.y * a;
    V3 { x: L::ONE + sign * n.x * n.x * a, y: sign * b, z: -sign * n.x }
}

/// Radiance of a chunk of pixels at eye-relative positions `p` with unit normals `n` and
/// materials `material` (one per lane, [`MISS`] for none).
#[inline(always)]
#[must_use]
pub fn shade_chunk<L: Lane, const CLIPLESS: bool>(
    p: V3<L>,
    n: V3<L>,
    material: &[u32],
    tables: &MaterialTables,
    lights: &[KernelLight],
) -> [L; 3] {
    let zero = L::ZERO;
    let hit = L::mask_from(|l| material[l] != MISS);
    let mut rgb = [zero; 3];
    if hit.none() {
        return rgb;
    }
    let mut hit_material = [0u32; MAX_LANES];
    for (m, &h) in hit_material.iter_mut().zip(material) {
        *m = if h == MISS { 0 } else { h };
    }
    let material = &hit_material[..L::N];
    // The frame of `ShadingFrame::new(n, -p)`.
    let v = p.scale(-L::ONE / p.dot(p).sqrt());
    let cos_theta = n.dot(v);
    let valid = hit & cos_theta.simd_gt(zero);
    if valid.none() {
        return rgb;
    }
    let tangent = v.minus(n.scale(cos_theta));
    let t_len2 = tangent.dot(tangent);
    let has_tangent = t_len2.simd_gt(L::splat(1e-30));
    let mut t1 = tangent.scale(L::ONE / t_len2.sqrt());
    if !(has_tangent | not(valid)).all() {
        t1 = V3::select(has_tangent, t1, any_orthonormal(n));
    }
    let t2 = n.cross(t1);
    let entry = tables.lookup_lanes(material, cos_theta);
    let colors: [L; 6] = tables.colors(material);
    let mut specular_albedo = [zero; 3];
    for (albedo, f0) in specular_albedo.iter_mut().zip(colors) {
        *albedo = f0 * entry.norm + (L::ONE - f0) * entry.fresnel;
    }
    let diffuse_color = [colors[3], colors[4], colors[5]];
    // p in the local frame: a vertex L maps to R L - R p.
    let p_local = V3 { x: t1.dot(p), y: t2.dot(p), z: n.dot(p) };
    let frame = Frame { t1, t2, n, p_local };
    let m_inv = entry.m_inv;
    for light in lights {
        let normal = V3::splat(light.normal);
        let side = normal.dot(p) - L::splat(light.plane);
        // A one-sided light lights its normal's side only; a point in the light's plane sees
        // none of it (both exactly 0 in the scalar path).
        let side_ok = if light.two_sided { side.simd_ne(zero) } else { side.simd_gt(zero) };
        let lanes = valid & side_ok;
        if lanes.none() {
            continue;
        }
        let vertices = &light.vertices[..light.len];
        let integrals = if CLIPLESS && light.horizon == Horizon::SphereApproximation {
            sphere_approximation(&frame, vertices, m_inv, lanes, side)
        } else {
            clipped(&frame, vertices, m_inv, lanes, side)
        };
        let Some((diffuse, specular)) = integrals else { continue };
        for c in 0..3 {
            let radiance = L::splat(light.radiance[c]);
            rgb[c] += radiance * (diffuse_color[c] * diffuse + specular_albedo[c] * specular);
        }
    }
    rgb
}

/// Seen from its front (`side > 0`) a light is counter-clockwise from the origin: -1 there
/// flips its contour integrals, 1 elsewhere.
#[inline(always)]
fn orientation<L: Lane>(side: L) -> L {
    side.simd_gt(L::ZERO).select(-L::ONE, L::ONE)
}

/// Both integrals (diffuse, specular) of a light clipped to the horizon, oriented, in the lanes
/// that see some of it (zero elsewhere); `None` when none does.
#[inline(always)]
fn clipped<L: Lane>(frame: &Frame<L>, vertices: &[[f32; 3]], m_inv: [L; 4], lanes: L, side: L) -> Option<(L, L)> {
    let zero = L::ZERO;
    let integrals = match vertices.len() {
        3 => integrals_n::<_, 3>(frame, vertices, m_inv, lanes),
        4 => integrals_n::<_, 4>(frame, vertices, m_inv, lanes),
        5 => integrals_n::<_, 5>(frame, vertices, m_inv, lanes),
        6 => integrals_n::<_, 6>(frame, vertices, m_inv, lanes),
        _ => {
            let mut local = [V3::default(); MAX_VERTICES];
            for (v, w) in local.iter_mut().zip(vertices) {
                *v = frame.vertex(*w);
            }
            integrals(&local[..vertices.len()], m_inv, lanes)
        }
    };
    let (lanes, diffuse, specular) = integrals?;
    let orientation = orientation(side);
    let diffuse = lanes.select((orientation * diffuse).max(zero), zero);
    let specular = lanes.select((orientation * specular).max(zero), zero);
    Some((diffuse, specular))
}

/// Both integrals (diffuse, specular) of a light by the sphere approximation ([`sphere_integrals`]) in the lanes
/// that see some vertex above the horizon (zero elsewhere; `None` when none does), as
/// `cpu::shade_point_with(.., Horizon::SphereApproximation)` computes them.
#[inline(always)]
fn sphere_approximation<L: Lane>(
    frame: &Frame<L>,
    vertices: &[[f32; 3]],
    m_inv: [L; 4],
    lanes: L,
    side: L,
) -> Option<(L, L)> {
    let zero = L::ZERO;
    let mut local = [V3::default(); MAX_VERTICES];
    let mut any_above = zero;
    for (v, w) in local.iter_mut().zip(vertices) {
        *v = frame.vertex(*w);
        any_above |= v.z.simd_gt(zero);
    }
    let lanes = lanes & any_above;
    if lanes.none() {
        return None;
    }
    let (diffuse, specular) = sphere_integrals(&local[..vertices.len()], m_inv, orientation(side));
    Some((lanes.select(diffuse, zero), lanes.select(specular, zero)))
}

/// Each lane's local shading frame `(T1, T2, N)` and its point `R p` in it.
struct Frame<L> {
    t1: V3<L>,
    t2: V3<L>,
    n: V3<L>,
    p_local: V3<L>,
}

impl<L: Lane> Frame<L> {
    /// The eye-relative vertex `w` relative to each lane's point, in its local frame:
    /// `R w - R p`. (A method, not a closure: closures may be left out of line, without the
    /// AVX2 path's target features.)
    #[inline(always)]
    fn vertex(&self, w: [f32; 3]) -> V3<L> {
        let w = V3::splat(w);
        V3 { x: self.t1.dot(w) - self.p_local.x, y: self.t2.dot(w) - self.p_local.y, z: self.n.dot(w) - self.p_local.z }
    }
}

/// Both integrals of a `count`-gon (vertex `k` is `local[k]`) in `lanes`, and the lanes that
/// see some of it above the horizon (`None` when none does: exactly 0, as in the scalar path).
#[inline(always)]
fn integrals<L: Lane>(local: &[V3<L>], m_inv: [L; 4], lanes: L) -> Option<(L, L, L)> {
    let (any_above, all_in) = horizon_masks(local);
    let lanes = lanes & any_above;
    if lanes.none() {
        return None;
    }
    let (diffuse, specular) =
        if (all_in | not(lanes)).all() { above_horizon(local, m_inv, lanes) } else { crossing_horizon(local, m_inv) };
    Some((lanes, diffuse, specular))
}

/// The lanes where some vertex is above the horizon (`z > 0`), and where all are on or above it.
#[inline(always)]
fn horizon_masks<L: Lane>(local: &[V3<L>]) -> (L, L) {
    let (mut any_above, mut all_in) = (L::ZERO, L::ALL);
    for v in local {
        any_above |= v.z.simd_gt(L::ZERO);
        all_in &= v.z.simd_ge(L::ZERO);
    }
    (any_above, all_in)
}

/// [`integrals`] for an `N`-gon known at compile time: each vertex computed once.
#[inline(always)]
fn integrals_n<L: Lane, const N: usize>(
    frame: &Frame<L>,
    world: &[[f32; 3]],
    m_inv: [L; 4],
    lanes: L,
) -> Option<(L, L, L)> {
    let mut vertices = [V3::default(); N];
    for (v, w) in vertices.iter_mut().zip(world) {
        *v = frame.vertex(*w);
    }
    let (any_above, all_in) = horizon_masks(&vertices);
    let lanes = lanes & any_above;
    if lanes.none() {
        return None;
    }
    let (diffuse, specular) = if (all_in | not(lanes)).all() {
        above_horizon_n(vertices, m_inv, lanes)
    } else {
        crossing_horizon(&vertices, m_inv)
    };
    Some((lanes, diffuse, specular))
}

/// Both integrals of a `count`-gon (vertex `k` is `local[k]`) entirely above the horizon in
/// every lane that counts (`lanes`): no first clip, each vertex normalised once. The specular
/// sum assumes the image under `M^-1` is above the plane too and is redone with the clip when
/// it is not.
#[inline(always)]
fn above_horizon<L: Lane>(local: &[V3<L>], m_inv: [L; 4], lanes: L) -> (L, L) {
    let count = local.len();
    let ltc = LtcClipSum::new(m_inv);
    let first = local[0];
    let (first_unit, first_image) = (first.normalize_or_zero(), ltc.transform(first));
    let first_image_unit = first_image.normalize_or_zero();
    let (mut unit, mut image_unit) = (first_unit, first_image_unit);
    let mut image_in = first_image.z.simd_ge(L::ZERO);
    let (mut diffuse, mut specular) = (L::ZERO, L::ZERO);
    for k in 1..=count {
        // Past the last vertex, the first closes the contour.
        let (next_unit, next_image_unit) = match local.get(k) {
            None => (first_unit, first_image_unit),
            Some(&v) => {
                let image = ltc.transform(v);
                image_in &= image.z.simd_ge(L::ZERO);
                (v.normalize_or_zero(), image.normalize_or_zero())
            }
        };
        diffuse += edge_z(unit, next_unit);
        specular += edge_z(image_unit, next_image_unit);
        (unit, image_unit) = (next_unit, next_image_unit);
    }
    if !(image_in | not(lanes)).all() {
        let mut ltc = ltc;
        for k in 0..count {
            ltc.segment(local[k], local[(k + 1) % count], L::ALL);
        }
        specular = ltc.finish();
    }
    (diffuse, specular)
}

/// [`above_horizon`] for an `N`-gon known at compile time (its vertices given): each vertex's unit direction and
/// unit image computed once into arrays, then the edges summed, so the compiler can keep the
/// vertex pass and the edge pass free of each other's registers.
#[inline(always)]
fn above_horizon_n<L: Lane, const N: usize>(vertices: [V3<L>; N], m_inv: [L; 4], lanes: L) -> (L, L) {
    let ltc = LtcClipSum::new(m_inv);
    let mut images = [V3::default(); N];
    for (image, v) in images.iter_mut().zip(&vertices) {
        *image = ltc.transform(*v);
    }
    let mut image_in = L::ALL;
    for v in &images {
        image_in &= v.z.simd_ge(L::ZERO);
    }
    let mut units = [V3::default(); N];
    for (unit, v) in units.iter_mut().zip(&vertices) {
        *unit = v.normalize_or_zero();
    }
    let (mut diffuse, mut specular) = (L::ZERO, L::ZERO);
    for k in 0..N {
        diffuse += edge_z(units[k], units[(k + 1) % N]);
    }
    if (image_in | not(lanes)).all() {
        let mut image_units = [V3::default(); N];
        for (unit, v) in image_units.iter_mut().zip(&images) {
            *unit = v.normalize_or_zero();
        }
        for k in 0..N {
            specular += edge_z(image_units[k], image_units[(k + 1) % N]);
        }
    } else {
        let mut ltc = ltc;
        for k in 0..N {
            ltc.transformed_segment(images[k], images[(k + 1) % N], L::ALL);
        }
        specular = ltc.finish();
    }
    (diffuse, specular)
}

/// Both integrals of a polygon that crosses the horizon in some lane: the first clip streams
/// its segments into the diffuse sum and into the LTC's transform and second clip.
#[inline(always)]
fn crossing_horizon<L: Lane>(local: &[V3<L>], m_inv: [L; 4]) -> (L, L) {
    let count = local.len();
    let mut diffuse = EdgeSum::default();
    let mut ltc = LtcClipSum::new(m_inv);
    let mut horizon = HorizonClip::new();
    let first = local[0];
    let mut a = first;
    for k in 1..=count {
        let b = local.get(k).copied().unwrap_or(first);
        horizon.segment(a, b, L::ALL, &mut Tee(&mut diffuse, &mut ltc));
        a = b;
    }
    horizon.finish(&mut Tee(&mut diffuse, &mut ltc));
    (diffuse.sum, ltc.finish())
}
