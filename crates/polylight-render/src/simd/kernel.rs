//! The shading kernel: a chunk of G-buffer pixels at a time (lanes::LANES), every light, specular and diffuse.
//!
//! Per chunk of pixels: the local frame `(T1, T2, N)` of `polylight::ShadingFrame` and one
//! table lookup per pixel; then per light, the vertices relative to each pixel in its local
//! frame, the side test, and the two contour integrals of `cpu::shade_point`:
//! - diffuse: the light clipped to `z >= 0`, its form factor;
//! - specular: the light clipped to the true horizon, transformed by `M^-1`, clipped again,
//!   its form factor (Heitz et al. 2016, eq. 10, with the horizon clip of
//!   `polylight::polygon::transformed_form_factor(.., clip_horizon_first = true)`).
//!
//! Lanes never branch: the branches are on whole chunks (no lane needs clipping, no lane sees
//! the light), which is the common case, so it is also the fast one.

use super::clip::{EdgeSum, HorizonClip, LtcClipSum, SegmentSink, Tee};
use super::edge::edge_z;
use super::gbuffer::{GBuffer, MISS};
use super::lanes::{ALL, LANES, Lanes, NONE, UintLanes, V3, not};
use super::light::KernelLight;
use super::table::MaterialTables;

/// Shades the pixels of `gbuffer` into `out` (radiance toward the eye, linear RGB; misses and
/// views at or below the horizon are black, as in `cpu::shade_point`). Non-finite results are
/// written as 0 and counted; returns the count. `out` holds at least `gbuffer.len()` pixels;
/// `gbuffer` must be padded ([`GBuffer::pad`]).
pub fn shade_gbuffer(
    gbuffer: &GBuffer,
    tables: &MaterialTables,
    lights: &[KernelLight],
    out: &mut [[f32; 3]],
) -> usize {
    let mut non_finite = 0;
    let len = gbuffer.len().min(out.len());
    let lanes = |v: &Vec<f32>, i: usize| Lanes::new(v[i..i + LANES].try_into().expect("padded G-buffer"));
    for start in (0..len).step_by(LANES) {
        let [px, py, pz] = &gbuffer.position;
        let [nx, ny, nz] = &gbuffer.normal;
        let p = V3 { x: lanes(px, start), y: lanes(py, start), z: lanes(pz, start) };
        let n = V3 { x: lanes(nx, start), y: lanes(ny, start), z: lanes(nz, start) };
        let material: [u32; LANES] = gbuffer.material[start..start + LANES].try_into().expect("padded G-buffer");
        let rgb = shade_chunk(p, n, material, tables, lights);
        let finite = (rgb[0].is_finite() & rgb[1].is_finite() & rgb[2].is_finite()).to_bitmask();
        let rgb = rgb.map(Lanes::to_array);
        let pixels = &mut out[start..len.min(start + LANES)];
        if finite == (1 << LANES) - 1 && pixels.len() == LANES {
            // The common case: a whole chunk of finite pixels, interleaved without branches.
            let interleaved: [f32; 3 * LANES] = std::array::from_fn(|i| rgb[i % 3][i / 3]);
            pixels.as_flattened_mut().copy_from_slice(&interleaved);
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
fn any_orthonormal(n: V3) -> V3 {
    let sign = Lanes::ONE.copysign(n.z);
    let a = -Lanes::ONE / (sign + n.z);
    let b = n.x * n.y * a;
    V3 { x: Lanes::ONE + sign * n.x * n.x * a, y: sign * b, z: -sign * n.x }
}

/// Radiance of a chunk of pixels at eye-relative positions `p` with unit normals `n`.
#[inline(always)]
#[must_use]
pub fn shade_chunk(
    p: V3,
    n: V3,
    material: [u32; LANES],
    tables: &MaterialTables,
    lights: &[KernelLight],
) -> [Lanes; 3] {
    let zero = Lanes::ZERO;
    let miss = UintLanes::new(material).simd_eq(UintLanes::splat(MISS));
    let hit = not(Lanes::from_bits(miss));
    let mut rgb = [zero; 3];
    if hit.none() {
        return rgb;
    }
    let material = if miss.none() { material } else { material.map(|m| if m == MISS { 0 } else { m }) };
    // The frame of `ShadingFrame::new(n, -p)`.
    let v = p.scale(-Lanes::ONE / p.dot(p).sqrt());
    let cos_theta = n.dot(v);
    let valid = hit & cos_theta.simd_gt(zero);
    if valid.none() {
        return rgb;
    }
    let tangent = v.minus(n.scale(cos_theta));
    let t_len2 = tangent.dot(tangent);
    let has_tangent = t_len2.simd_gt(Lanes::splat(1e-30));
    let mut t1 = tangent.scale(Lanes::ONE / t_len2.sqrt());
    if !(has_tangent | not(valid)).all() {
        t1 = V3::select(has_tangent, t1, any_orthonormal(n));
    }
    let t2 = n.cross(t1);
    let entry = tables.lookup_lanes(material, cos_theta);
    let colors = tables.colors(material);
    let specular_albedo: [Lanes; 3] =
        std::array::from_fn(|c| colors[c] * entry.norm + (Lanes::ONE - colors[c]) * entry.fresnel);
    let diffuse_color = [colors[3], colors[4], colors[5]];
    // p in the local frame: a vertex L maps to R L - R p.
    let p_local = V3 { x: t1.dot(p), y: t2.dot(p), z: n.dot(p) };
    for light in lights {
        let normal = V3::splat(light.normal);
        let side = normal.dot(p) - Lanes::splat(light.plane);
        // A one-sided light lights its normal's side only; a point in the light's plane sees
        // none of it (both exactly 0 in the scalar path).
        let side_ok = if light.two_sided { side.simd_ne(zero) } else { side.simd_gt(zero) };
        let lanes = valid & side_ok;
        if lanes.none() {
            continue;
        }
        let vertices = &light.vertices[..light.len];
        // Vertex `w` relative to each point, in its local frame: `R w - R p`. Cheap enough to
        // recompute in each pass, which keeps every pass in registers.
        let local = |k: usize| {
            let w = V3::splat(vertices[k]);
            V3 { x: t1.dot(w) - p_local.x, y: t2.dot(w) - p_local.y, z: n.dot(w) - p_local.z }
        };
        let m_inv = entry.m_inv;
        let integrals = match vertices.len() {
            3 => integrals_n::<3>(&local, m_inv, lanes),
            4 => integrals_n::<4>(&local, m_inv, lanes),
            5 => integrals_n::<5>(&local, m_inv, lanes),
            6 => integrals_n::<6>(&local, m_inv, lanes),
            count => integrals(count, local, m_inv, lanes),
        };
        let Some((lanes, diffuse, specular)) = integrals else { continue };
        // Seen from its front (side > 0) a light is counter-clockwise from the origin: flip it.
        let orientation = side.simd_gt(zero).select(-Lanes::ONE, Lanes::ONE);
        let diffuse = lanes.select((orientation * diffuse).max(zero), zero);
        let specular = lanes.select((orientation * specular).max(zero), zero);
        for c in 0..3 {
            let radiance = Lanes::splat(light.radiance[c]);
            rgb[c] += radiance * (diffuse_color[c] * diffuse + specular_albedo[c] * specular);
        }
    }
    rgb
}

/// Both integrals of a `count`-gon (vertex `k` is `local(k)`) in `lanes`, and the lanes that
/// see some of it above the horizon (`None` when none does: exactly 0, as in the scalar path).
#[inline(always)]
fn integrals(
    count: usize,
    local: impl Fn(usize) -> V3,
    m_inv: [Lanes; 4],
    lanes: Lanes,
) -> Option<(Lanes, Lanes, Lanes)> {
    let zero = Lanes::ZERO;
    let (mut any_above, mut all_in) = (NONE, ALL);
    for k in 0..count {
        let z = local(k).z;
        any_above |= z.simd_gt(zero);
        all_in &= z.simd_ge(zero);
    }
    let lanes = lanes & any_above;
    if lanes.none() {
        return None;
    }
    let (diffuse, specular) = if (all_in | not(lanes)).all() {
        above_horizon(count, local, m_inv, lanes)
    } else {
        crossing_horizon(count, local, m_inv)
    };
    Some((lanes, diffuse, specular))
}

/// [`integrals`] for an `N`-gon known at compile time: each vertex computed once.
#[inline(always)]
fn integrals_n<const N: usize>(
    local: impl Fn(usize) -> V3,
    m_inv: [Lanes; 4],
    lanes: Lanes,
) -> Option<(Lanes, Lanes, Lanes)> {
    let zero = Lanes::ZERO;
    let vertices: [V3; N] = std::array::from_fn(&local);
    let any_above = vertices.iter().fold(NONE, |m, v| m | v.z.simd_gt(zero));
    let all_in = vertices.iter().fold(ALL, |m, v| m & v.z.simd_ge(zero));
    let lanes = lanes & any_above;
    if lanes.none() {
        return None;
    }
    let (diffuse, specular) = if (all_in | not(lanes)).all() {
        above_horizon_n(vertices, m_inv, lanes)
    } else {
        crossing_horizon(N, |k| vertices[k], m_inv)
    };
    Some((lanes, diffuse, specular))
}

/// Both integrals of a `count`-gon (vertex `k` is `local(k)`) entirely above the horizon in
/// every lane that counts (`lanes`): no first clip, each vertex normalised once. The specular
/// sum assumes the image under `M^-1` is above the plane too and is redone with the clip when
/// it is not.
#[inline(always)]
fn above_horizon(count: usize, local: impl Fn(usize) -> V3, m_inv: [Lanes; 4], lanes: Lanes) -> (Lanes, Lanes) {
    let ltc = LtcClipSum::new(m_inv);
    let first = local(0);
    let (first_unit, first_image) = (first.normalize_or_zero(), ltc.transform(first));
    let first_image_unit = first_image.normalize_or_zero();
    let (mut unit, mut image_unit) = (first_unit, first_image_unit);
    let mut image_in = first_image.z.simd_ge(Lanes::ZERO);
    let (mut diffuse, mut specular) = (Lanes::ZERO, Lanes::ZERO);
    for k in 1..=count {
        let (next_unit, next_image_unit) = if k == count {
            (first_unit, first_image_unit)
        } else {
            let v = local(k);
            let image = ltc.transform(v);
            image_in &= image.z.simd_ge(Lanes::ZERO);
            (v.normalize_or_zero(), image.normalize_or_zero())
        };
        diffuse += edge_z(unit, next_unit);
        specular += edge_z(image_unit, next_image_unit);
        (unit, image_unit) = (next_unit, next_image_unit);
    }
    if !(image_in | not(lanes)).all() {
        let mut ltc = ltc;
        for k in 0..count {
            ltc.segment(local(k), local((k + 1) % count), ALL);
        }
        specular = ltc.finish();
    }
    (diffuse, specular)
}

/// [`above_horizon`] for an `N`-gon known at compile time (its vertices given): each vertex's unit direction and
/// unit image computed once into arrays, then the edges summed, so the compiler can keep the
/// vertex pass and the edge pass free of each other's registers.
#[inline(always)]
fn above_horizon_n<const N: usize>(vertices: [V3; N], m_inv: [Lanes; 4], lanes: Lanes) -> (Lanes, Lanes) {
    let ltc = LtcClipSum::new(m_inv);
    let images: [V3; N] = std::array::from_fn(|k| ltc.transform(vertices[k]));
    let image_in = images.iter().fold(ALL, |m, v| m & v.z.simd_ge(Lanes::ZERO));
    let units: [V3; N] = std::array::from_fn(|k| vertices[k].normalize_or_zero());
    let (mut diffuse, mut specular) = (Lanes::ZERO, Lanes::ZERO);
    for k in 0..N {
        diffuse += edge_z(units[k], units[(k + 1) % N]);
    }
    if (image_in | not(lanes)).all() {
        let image_units: [V3; N] = std::array::from_fn(|k| images[k].normalize_or_zero());
        for k in 0..N {
            specular += edge_z(image_units[k], image_units[(k + 1) % N]);
        }
    } else {
        let mut ltc = ltc;
        for k in 0..N {
            ltc.transformed_segment(images[k], images[(k + 1) % N], ALL);
        }
        specular = ltc.finish();
    }
    (diffuse, specular)
}

/// Both integrals of a polygon that crosses the horizon in some lane: the first clip streams
/// its segments into the diffuse sum and into the LTC's transform and second clip.
#[inline(always)]
fn crossing_horizon(count: usize, local: impl Fn(usize) -> V3, m_inv: [Lanes; 4]) -> (Lanes, Lanes) {
    let mut diffuse = EdgeSum::default();
    let mut ltc = LtcClipSum::new(m_inv);
    let mut horizon = HorizonClip::new();
    let first = local(0);
    let mut a = first;
    for k in 1..=count {
        let b = if k == count { first } else { local(k) };
        horizon.segment(a, b, ALL, &mut Tee(&mut diffuse, &mut ltc));
        a = b;
    }
    horizon.finish(&mut Tee(&mut diffuse, &mut ltc));
    (diffuse.sum, ltc.finish())
}
