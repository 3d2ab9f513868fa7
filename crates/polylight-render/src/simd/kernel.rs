//! The shading kernel: a chunk of G-buffer pixels at a time (`Lane::N`), every light, specular and diffuse.
//!
//! Per chunk of pixels: the local frame `(T1, T2, N)` of `polylight::ShadingFrame` and one
//! table lookup per pixel; then per light, the vertices relative to each pixel in its local
//! frame, the side test, and the two contour integrals of `cpu::shade_point`:
//! - diffuse: the light clipped to `z >= 0`, its form factor;
//! - specular: the light clipped to the true horizon, transformed by `M^-1`, clipped again,
//!   its form factor (Heitz et al. 2016, eq. 10, with the horizon clip of
//!   `polylight::polygon::transformed_form_factor(.., clip_horizon_first = true)`);
//! - for each light and aligned group of 8 pixels, one of two forms of the same sums: from
//!   unit vectors when the light is near (within 16 times its radius), from edge vectors,
//!   accurate for small far lights, otherwise (`integrals_far`);
//! - or, for a light marked with the sphere approximation, both unclipped vector form factors
//!   through the clipped cap ([`super::clipless`]).
//!
//! Lanes never branch: the branches are on whole chunks (no lane needs clipping, no lane sees
//! the light), which is the common case, so it is also the fast one.

use super::clip::{EdgeSum, HorizonClip, LtcClipSum, Tee};
use super::clipless::sphere_integrals;
use super::edge::{edge_z, edge_z_along};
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
/// ([`KernelLight::horizon`]); without it every light is clipped and the exact path carries no
/// clipless branch in its light loop (a run-time branch there slows the exact frame; see
/// `cargo bench -p polylight-render --bench frame` and `docs/performance.md`).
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
        // The aligned 8 pixels this chunk belongs to (one chunk of 8 lanes, two of 4), whose
        // positions choose each light's form ([`FAR`]) alike on every path.
        let mut group = [V3::default(); 2];
        let group_start = start - start % 8;
        for (k, g) in group.iter_mut().enumerate().take(8 / L::N) {
            let (from, to) = (group_start + k * L::N, group_start + (k + 1) * L::N);
            *g = V3 { x: L::load(&px[from..to]), y: L::load(&py[from..to]), z: L::load(&pz[from..to]) };
        }
        let rgb = shade_chunk::<L, CLIPLESS>(p, n, material, &group[..8 / L::N], tables, lights);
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
/// materials `material` (one per lane, [`MISS`] for none); `group` holds the positions of the
/// aligned 8 pixels the chunk belongs to (itself included).
#[inline(always)]
#[must_use]
pub fn shade_chunk<L: Lane, const CLIPLESS: bool>(
    p: V3<L>,
    n: V3<L>,
    material: &[u32],
    group: &[V3<L>],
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
        let integrals = if CLIPLESS && light.horizon == Horizon::SphereApproximation {
            sphere_approximation(&frame, &light.vertices[..light.len], m_inv, lanes, side)
        } else {
            clipped(&frame, light, m_inv, lanes, side, is_far(group, light))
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
fn clipped<L: Lane>(
    frame: &Frame<L>,
    light: &KernelLight,
    m_inv: [L; 4],
    lanes: L,
    side: L,
    far: bool,
) -> Option<(L, L)> {
    let zero = L::ZERO;
    let integrals = match (light.len, far) {
        (3, false) => integrals_near::<_, 3>(frame, light, 3, m_inv, lanes),
        (4, false) => integrals_near::<_, 4>(frame, light, 4, m_inv, lanes),
        (5, false) => integrals_near::<_, 5>(frame, light, 5, m_inv, lanes),
        (6, false) => integrals_near::<_, 6>(frame, light, 6, m_inv, lanes),
        (count, false) => integrals_near::<_, MAX_VERTICES>(frame, light, count, m_inv, lanes),
        (3, true) => integrals_far::<_, 3>(frame, light, 3, m_inv, lanes),
        (4, true) => integrals_far::<_, 4>(frame, light, 4, m_inv, lanes),
        (count, true) => integrals_far::<_, MAX_VERTICES>(frame, light, count, m_inv, lanes),
    };
    let (lanes, diffuse, specular) = integrals?;
    let orientation = orientation(side);
    let diffuse = lanes.select((orientation * diffuse).max(zero), zero);
    let specular = lanes.select((orientation * specular).max(zero), zero);
    Some((diffuse, specular))
}

/// Both integrals (diffuse, specular) of a light by the sphere approximation ([`sphere_integrals`]) in the lanes
/// that see some vertex above the horizon (zero elsewhere; `None` when none does), as
/// `cpu::shade_point(.., Horizon::SphereApproximation)` computes them.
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

    /// The world-space direction or offset `o` in each lane's local frame: `R o`.
    #[inline(always)]
    fn rotate(&self, o: [f32; 3]) -> V3<L> {
        let o = V3::splat(o);
        V3 { x: self.t1.dot(o), y: self.t2.dot(o), z: self.n.dot(o) }
    }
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

/// Lights whose every pixel of a group of 8 is within `FAR` times their radius of their
/// centroid take [`integrals_near`]; the others [`integrals_far`]. Nearer, the near form's
/// `2^-24 (d / s)^2` is below `2^-24 FAR^2` (1.5e-5), and the near form is the cheaper one
/// (`cargo bench -p polylight-render --bench frame -- shade_1080p/quads_16`; figures in
/// `docs/performance.md`). Decided per aligned group of 8 pixels, not per chunk, so that a
/// pixel's form, and its bits, do not depend on the lane width.
const FAR: f32 = 16.0;

/// Whether some position of `group` is farther than [`FAR`] times `light`'s radius from its
/// centroid.
#[inline(always)]
fn is_far<L: Lane>(group: &[V3<L>], light: &KernelLight) -> bool {
    let centroid = V3::splat(light.centroid);
    let limit = L::splat((FAR * light.radius) * (FAR * light.radius));
    let mut far = false;
    for p in group {
        let d = centroid.minus(*p);
        far |= d.dot(d).simd_gt(limit).any();
    }
    far
}

/// [`integrals_far`] for lights near every pixel of the group: each vertex relative to the
/// pixel directly (`R w - R p`), its unit direction and unit image, no edge vectors.
#[inline(always)]
fn integrals_near<L: Lane, const N: usize>(
    frame: &Frame<L>,
    light: &KernelLight,
    count: usize,
    m_inv: [L; 4],
    lanes: L,
) -> Option<(L, L, L)> {
    let mut vertices = [V3::default(); N];
    for (v, w) in vertices.iter_mut().zip(&light.vertices[..count]) {
        *v = frame.vertex(*w);
    }
    let vertices = &vertices[..count];
    let (any_above, all_in) = horizon_masks(vertices);
    let lanes = lanes & any_above;
    if lanes.none() {
        return None;
    }
    let (diffuse, specular) = if (all_in | not(lanes)).all() {
        above_horizon_near::<L, N>(vertices, m_inv, lanes)
    } else {
        crossing_horizon(vertices, m_inv)
    };
    Some((lanes, diffuse, specular))
}

/// Both integrals of a polygon entirely above the horizon in every lane that counts (`lanes`),
/// from each vertex's unit direction and unit image (each computed once). The specular sum
/// assumes the image under `M^-1` is above the plane too and is clipped when it is not (both
/// forms give a lane the same bits: the clip passes unclipped segments through).
#[inline(always)]
fn above_horizon_near<L: Lane, const N: usize>(vertices: &[V3<L>], m_inv: [L; 4], lanes: L) -> (L, L) {
    let count = vertices.len();
    let ltc = LtcClipSum::new(m_inv);
    let mut images = [V3::default(); N];
    let mut image_in = L::ALL;
    for (image, v) in images.iter_mut().zip(vertices) {
        *image = ltc.transform(*v);
        image_in &= image.z.simd_ge(L::ZERO);
    }
    let images = &images[..count];
    let mut units = [V3::default(); N];
    for (unit, v) in units.iter_mut().zip(vertices) {
        *unit = v.normalize_or_zero();
    }
    let mut diffuse = L::ZERO;
    for k in 0..count {
        diffuse += edge_z(units[k], units[next(k, count)]);
    }
    if !(image_in | not(lanes)).all() {
        let mut ltc = ltc;
        for k in 0..count {
            ltc.transformed_segment(images[k], images[next(k, count)], L::ALL);
        }
        return (diffuse, ltc.finish());
    }
    for (unit, v) in units.iter_mut().zip(images) {
        *unit = v.normalize_or_zero();
    }
    let mut specular = L::ZERO;
    for k in 0..count {
        specular += edge_z(units[k], units[next(k, count)]);
    }
    (diffuse, specular)
}

/// Both integrals of the first `count` vertices of `light` (`count == N` for polygons unrolled
/// at compile time, `N = MAX_VERTICES` for the others) in `lanes`, and the lanes that see some
/// of it above the horizon (`None` when none does: exactly 0, as in the scalar path); the form
/// for lights far from the pixels compared with their size `s`.
///
/// Vertex `k` is `base + R o_k`: the centroid relative to each pixel in its local frame plus
/// the vertex's rotated offset from it, and edge `k` is `R o_(k+1) - R o_k`, a difference of
/// small numbers, exact to f32 rounding of `s`. The edge terms (each of order `s / d` at
/// distance `d`) cancel to a sum of order `(s / d)^2`; a vertex's rounding (`2^-24 d`) moves
/// a term by `2^-24 s / d` when its cross product is taken with the edge vector
/// ([`edge_z_along`]), so the sum keeps a relative error of about `2^-24 d / s`. From two
/// rounded unit vectors, as [`integrals_near`] does, it is `2^-24 (d / s)^2`, about 1% for a
/// 2 cm light 1.5 m away. `tests/cpu.rs` (`small_far_lights_keep_their_relative_accuracy`) and
/// the `kernel_accuracy` example measure both forms (figures in `docs/accuracy.md`). Lanes
/// where the light crosses the horizon still take the clipped unit-vector form
/// ([`crossing_horizon`]).
#[inline(always)]
fn integrals_far<L: Lane, const N: usize>(
    frame: &Frame<L>,
    light: &KernelLight,
    count: usize,
    m_inv: [L; 4],
    lanes: L,
) -> Option<(L, L, L)> {
    let base = frame.vertex(light.centroid);
    let mut rotated = [V3::default(); N];
    for (r, o) in rotated.iter_mut().zip(&light.offsets[..count]) {
        *r = frame.rotate(*o);
    }
    let mut vertices = [V3::default(); N];
    for (v, r) in vertices.iter_mut().zip(&rotated[..count]) {
        *v = base.plus(*r);
    }
    let vertices = &vertices[..count];
    let (any_above, all_in) = horizon_masks(vertices);
    let lanes = lanes & any_above;
    if lanes.none() {
        return None;
    }
    // A lane's result must not depend on its chunk's other lanes (the AVX2 and portable paths
    // chunk pixels by 8 and 4 and give the same bits): where some lanes clip and others do
    // not, both forms are computed and each lane takes its own.
    // (No closures here: they may be compiled out of line, without the AVX2 path's features.)
    let unclipped = all_in & lanes;
    let some_clip = !(all_in | not(lanes)).all();
    let clipped = if some_clip { crossing_horizon(vertices, m_inv) } else { (L::ZERO, L::ZERO) };
    if some_clip && unclipped.none() {
        return Some((lanes, clipped.0, clipped.1));
    }
    let (mut diffuse, mut specular) = above_horizon_far::<L, N>(base, &rotated[..count], vertices, m_inv, unclipped);
    if some_clip {
        diffuse = unclipped.select(diffuse, clipped.0);
        specular = unclipped.select(specular, clipped.1);
    }
    Some((lanes, diffuse, specular))
}

/// The vertex after `k` in a closed contour of `count`.
#[inline(always)]
fn next(k: usize, count: usize) -> usize {
    if k + 1 == count { 0 } else { k + 1 }
}

/// Both integrals of a polygon (`base`, the `rotated` offsets and the `vertices` as in
/// [`integrals_far`], at most `N`)
/// entirely above the horizon in every lane that counts (`lanes`): no first clip, each
/// vertex's inverse length computed once. Lanes whose image under `M^-1` crosses the plane
/// take the clipped image instead.
#[inline(always)]
fn above_horizon_far<L: Lane, const N: usize>(
    base: V3<L>,
    rotated: &[V3<L>],
    vertices: &[V3<L>],
    m_inv: [L; 4],
    lanes: L,
) -> (L, L) {
    let count = vertices.len();
    let ltc = LtcClipSum::new(m_inv);
    // The diffuse contour first, then the image's: fewer values live at once.
    let mut inverse = [L::ZERO; N];
    for (inv, v) in inverse.iter_mut().zip(vertices) {
        *inv = inverse_length(*v);
    }
    let mut diffuse = L::ZERO;
    for k in 0..count {
        let j = next(k, count);
        diffuse += edge_z_along(vertices[k], vertices[j], rotated[j].minus(rotated[k]), inverse[k] * inverse[j]);
    }
    // The image of the centroid once, then of each offset: `M^-1`'s cancellations (its
    // condition number reaches hundreds at low roughness) round the shared base, a
    // translation of the whole image, not each vertex.
    let image_base = ltc.transform(base);
    let (mut offsets, mut images) = ([V3::default(); N], [V3::default(); N]);
    let mut image_in = L::ALL;
    for ((offset, image), r) in offsets.iter_mut().zip(&mut images).zip(rotated) {
        *offset = ltc.transform(*r);
        *image = image_base.plus(*offset);
        image_in &= image.z.simd_ge(L::ZERO);
    }
    let images = &images[..count];
    // As in `integrals_far`: each lane its own form, clipped or not, whatever its neighbours.
    let unclipped = image_in & lanes;
    let some_clip = !(image_in | not(lanes)).all();
    let mut clipped = L::ZERO;
    if some_clip {
        let mut ltc = ltc;
        for k in 0..count {
            ltc.transformed_segment(images[k], images[next(k, count)], L::ALL);
        }
        clipped = ltc.finish();
        if unclipped.none() {
            return (diffuse, clipped);
        }
    }
    for (inv, v) in inverse.iter_mut().zip(images) {
        *inv = inverse_length(*v);
    }
    let mut specular = L::ZERO;
    for k in 0..count {
        let j = next(k, count);
        specular += edge_z_along(images[k], images[j], offsets[j].minus(offsets[k]), inverse[k] * inverse[j]);
    }
    if some_clip {
        specular = unclipped.select(specular, clipped);
    }
    (diffuse, specular)
}

/// `1 / |v|`, with `|v|^2` floored at the smallest normal f32 (so a vertex at the shading point,
/// `v = 0`, contributes 0 as `normalize_or_zero` makes it, not NaN).
#[inline(always)]
fn inverse_length<L: Lane>(v: V3<L>) -> L {
    L::ONE / v.dot(v).max(L::splat(f32::MIN_POSITIVE)).sqrt()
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
