// polylight::texture: the fetch of textured quad lights (Heitz, Dupuy, Hill and Neubelt 2016,
// section 5.2 "Textured lights", eq. 14), the same math as polylight::texture::TextureFetch
// (f64 there, f32 here): where the lobe's average direction meets the quad and how blurred the
// fetch is. Pure functions: sampling the prefiltered texture is the caller's (its storage is
// the caller's choice).

import package::frame::any_orthonormal;

const TEXTURE_F32_MAX: f32 = 3.4028235e38;

// polylight::texture::inverse_bilinear: (u, v) with
// p = (1-u)(1-v) q0 + u(1-v) q1 + u v q2 + (1-u) v q3, for p in the plane of the quad (closed
// form: Quilez, "Inverse bilinear interpolation", 2010; stable roots: Press et al., Numerical
// Recipes, section 5.6), the root nearer the unit square; a degenerate quad falls back to the
// parallelogram q0, q1, q3. Given as h = p - q0 and the edges q1 - q0, q2 - q0, q3 - q0 (so
// the quad's shape keeps f32 precision far from the origin), with its normal `normal`.
fn tex_inverse_bilinear(hp: vec3<f32>, q1: vec3<f32>, q2: vec3<f32>, q3: vec3<f32>, normal: vec3<f32>) -> vec2<f32> {
    // Any orthonormal basis of the plane gives the same (u, v): the bilinear map commutes with
    // linear maps of the plane. The core's basis (any_orthonormal of the normal), normalised.
    let nn = normalize(normal);
    let x_axis = any_orthonormal(nn);
    let y_axis = cross(nn, x_axis);
    let e = vec2<f32>(dot(q1, x_axis), dot(q1, y_axis));
    let c = vec2<f32>(dot(q2, x_axis), dot(q2, y_axis));
    let f = vec2<f32>(dot(q3, x_axis), dot(q3, y_axis));
    let h = vec2<f32>(dot(hp, x_axis), dot(hp, y_axis));
    let g = c - e - f;
    // perp_dot(a, b) = a.x b.y - a.y b.x.
    let k2 = g.x * f.y - g.y * f.x;
    let k1 = e.x * f.y - e.y * f.x + h.x * g.y - h.y * g.x;
    let k0 = h.x * e.y - h.y * e.x;
    let discriminant = max(k1 * k1 - 4.0 * k0 * k2, 0.0);
    let qq = -0.5 * (k1 + select(-1.0, 1.0, k1 >= 0.0) * sqrt(discriminant));
    var best = vec2<f32>(0.5);
    var best_distance = TEXTURE_F32_MAX;
    var found = false;
    for (var r = 0u; r < 2u; r++) {
        // Division by zero is unspecified in WGSL: a root with a zero denominator is skipped
        // (the core's infinite root, dropped by its is_finite test).
        let denominator = select(qq, k2, r == 0u);
        let v = select(k0, qq, r == 0u) / select(1.0, denominator, denominator != 0.0);
        let dx = e.x + g.x * v;
        let dy = e.y + g.y * v;
        let u = select((h.y - f.y * v) / dy, (h.x - f.x * v) / dx, abs(dx) >= abs(dy));
        let uv = vec2<f32>(u, v);
        let off = uv - clamp(uv, vec2<f32>(0.0), vec2<f32>(1.0));
        let distance = dot(off, off);
        // A root of a vanishing k2 or qq is infinite or NaN: skipped (the core's is_finite).
        let finite = denominator != 0.0 && max(abs(dx), abs(dy)) > 0.0 && abs(u) < TEXTURE_F32_MAX && abs(v) < TEXTURE_F32_MAX;
        if finite && (!found || distance < best_distance) {
            best = uv;
            best_distance = distance;
            found = true;
        }
    }
    if !found {
        let det = e.x * f.y - e.y * f.x;
        let uv = vec2<f32>(h.x * f.y - h.y * f.x, e.x * h.y - e.y * h.x) / select(1.0, det, det != 0.0);
        best = select(vec2<f32>(0.5), uv, det != 0.0 && abs(uv.x) < TEXTURE_F32_MAX && abs(uv.y) < TEXTURE_F32_MAX);
    }
    return best;
}

// TextureFetch::new: where the ray along the lobe's average direction (the vector form factor
// of the transformed, clipped light) meets the quad's plane, as (u, v), and the footprint's blur
// sigma = FOOTPRINT_SCALE h / sqrt(A) (plane distance h, quad area A, in the transformed space;
// FOOTPRINT_SCALE = 0.75, polylight::texture::FOOTPRINT_SCALE). The quad is base + r_k.
struct TexFetch {
    uv: vec2<f32>,
    sigma: f32,
}

fn tex_fetch(base: vec3<f32>, r0: vec3<f32>, r1: vec3<f32>, r2: vec3<f32>, r3: vec3<f32>, direction: vec3<f32>) -> TexFetch {
    // Twice the vector area: the cross product of the diagonals.
    let n = cross(r2 - r0, r3 - r1);
    let n2 = dot(n, n);
    let centre = base + (r0 + r1 + r2 + r3) * 0.25;
    let offset = dot(n, centre);
    // Division by zero is unspecified in WGSL: guarded (a light reaching here has an area).
    let denominator = dot(n, direction);
    let t = offset / select(1.0, denominator, denominator != 0.0);
    var point = n * (offset / max(n2, 1e-30));
    if denominator != 0.0 && abs(t) < TEXTURE_F32_MAX && t > 0.0 {
        point = direction * t;
    }
    let length_n = sqrt(n2);
    let h = abs(offset) / max(length_n, 1e-30);
    let area = 0.5 * length_n;
    let sigma = select(0.0, 0.75 * h / sqrt(area), area > 0.0);
    let uv = tex_inverse_bilinear(point - (base + r0), r1 - r0, r2 - r0, r3 - r0, n);
    return TexFetch(uv, select(0.0, sigma, abs(sigma) < TEXTURE_F32_MAX));
}
