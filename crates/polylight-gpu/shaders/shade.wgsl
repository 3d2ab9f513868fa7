// Pass 2, shading: one full-screen triangle; each pixel reads its G-buffer texel and sums the
// LTC specular and diffuse of every light, the same math as polylight_render::shade_point
// (f64 there, f32 here, with the rational edge integral instead of atan2).
// Output: Rgba32Float, rgb = linear radiance, a = object index + 1 (0: nothing hit), negated
// when the radiance was not finite (then rgb = 0) so the host can count those pixels.

// glTF-style material as polylight_render::Material computes it. Host twin:
// gpu_types::MaterialData.
struct Material {
    diffuse: vec3<f32>,
    // Perceptual roughness sqrt(alpha), alpha clamped to Ggx::ALPHA_MIN: the table's u.
    roughness: f32,
    f0: vec3<f32>,
    pad0: f32,
}

// A polygonal light of up to 16 vertices. Vertices are stored as offsets from the centroid
// (computed in f64), which keeps the polygon's shape exact in f32 far from the origin.
// Host twin: gpu_types::LightData.
struct Light {
    radiance: vec3<f32>,
    vertex_count: u32,
    normal: vec3<f32>,
    two_sided: u32,
    centroid: vec3<f32>,
    pad0: u32,
    offsets: array<vec4<f32>, 16>,
}

@group(0) @binding(2) var<storage, read> materials: array<Material>;
@group(0) @binding(3) var<storage, read> lights: array<Light>;
// Layer 0: M^-1 (x, y, z, w); layer 1: (norm, fresnel, 0, 0). Linear, clamp to edge.
@group(0) @binding(4) var ltc_table: texture_2d_array<f32>;
@group(0) @binding(5) var ltc_sampler: sampler;
@group(0) @binding(6) var gbuffer_normal_t: texture_2d<f32>;
@group(0) @binding(7) var gbuffer_object: texture_2d<u32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

struct LtcEntry {
    m_inv: vec4<f32>,
    norm: f32,
    fresnel: f32,
}

// LtcTable::lookup: uv = (roughness, sqrt(1 - cos theta)) (N - 1) / N + 1/(2N), inputs
// clamped to [0, 1], filtered by the sampler at texel centres.
fn ltc_lookup(roughness: f32, cos_theta: f32) -> LtcEntry {
    let n = f32(textureDimensions(ltc_table).x);
    let scale = (n - 1.0) / n;
    let bias = 0.5 / n;
    let u = clamp(roughness, 0.0, 1.0) * scale + bias;
    let v = sqrt(clamp(1.0 - clamp(cos_theta, 0.0, 1.0), 0.0, 1.0)) * scale + bias;
    let m = textureSampleLevel(ltc_table, ltc_sampler, vec2<f32>(u, v), 0, 0.0);
    let a = textureSampleLevel(ltc_table, ltc_sampler, vec2<f32>(u, v), 1, 0.0);
    return LtcEntry(m, a.x, a.y);
}

// M^-1 = [[x, 0, z], [0, 1, 0], [y, 0, w]] (rows) applied to p (polylight::TableEntry).
fn apply_m_inv(m: vec4<f32>, p: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(m.x * p.x + m.z * p.z, p.y, m.y * p.x + m.w * p.z);
}

// theta / sin(theta) / (2 pi) from x = cos(theta) and sin2 = sin(theta)^2: the rational fit of
// Hill and Heitz, "Real-Time Area Lighting: a Journey from Research to Production" (SIGGRAPH
// 2016 course), exactly polylight::polygon::theta_over_sin_fast, with
// theta/sin = pi/sin - (pi - theta)/sin(pi - theta) for x < 0 and sin^2 bounded below by 1e-7.
// The f64 code takes sin^2 = 1 - x^2; in f32 that cancels completely for nearly opposite
// vertices (x = -1 + 5e-8 is one ulp from -1), so the caller passes |a x b|^2 instead.
fn theta_over_sin_fast(x: f32, sin2: f32) -> f32 {
    let y = abs(x);
    let a = 0.8543985 + (0.4965155 + 0.0145206 * y) * y;
    let b = 3.4175940 + (4.1616724 + y) * y;
    let v = a / b;
    if x > 0.0 {
        return v;
    }
    return 0.5 * inverseSqrt(max(sin2, 1e-7)) - v;
}

// Edge a -> a + e, from the edge vector e: (a x (a + e)).z = (a x e).z, computed from an e that
// is accurate on its own (a difference of small offsets from a common base point), not from
// two nearly equal points. For a light of size s at distance d the edge terms are O(s/d) but
// their sum is O((s/d)^2): the rounding of the base (2^-24 d) is a translation of the whole
// contour, whose first-order part cancels, so the error stays relative to the sum.
fn edge_z_from(a: vec3<f32>, e: vec3<f32>) -> f32 {
    let b = a + e;
    // A point at the origin contributes nothing (normalize_or_zero in the f64 code).
    if !(dot(a, a) > 0.0 && dot(b, b) > 0.0) {
        return 0.0;
    }
    let l = inverseSqrt(dot(a, a)) * inverseSqrt(dot(b, b));
    let c = cross(a, e) * l;
    return c.z * theta_over_sin_fast(dot(a, b) * l, dot(c, c));
}

// Points of a contour are `base + r`: one base per stage (the light's centroid in the local
// frame, scaled; its image under M^-1) and small offsets r, so edge vectors r_j - r_i keep the
// light's shape exact to f32 rounding of its size, not its distance.
//
// The clipping runs as three flat loops over one scratch array (one copy of each clip step and
// of the edge integral in the compiled shader: SIMD rasterisers such as llvmpipe execute every
// branch with lanes masked, so code size is time): (1) the light clipped to the horizon, (2)
// that contour through M^-1 clipped again, (3) both contour integrals.

// Sutherland-Hodgman of an n-gon against one plane gives at most 1.5 n points: each of the c
// crossed edges has an outside end, an outside vertex ends at most 2 of them, so the output
// (inside vertices + crossings) is at most n - c/2 + c <= 1.5 n. Horizon: n <= 16 -> 24;
// then M^-1 and the second clip: 1.5 x 24 = 36 (polylight's CONTOUR_CAPACITY is 40).
const HORIZON_CAPACITY: u32 = 24u;
const SPECULAR_CAPACITY: u32 = 36u;
// Horizon-clipped offsets at [0, m), the M^-1 clipped offsets at [HORIZON_CAPACITY, +q).
// Module scope: zero-initialised once per invocation, not once per light.
var<private> contour: array<vec3<f32>, 60>;

// The point where edge a -> b (offsets from `base`) crosses z = 0, with z set to exactly 0
// (polylight::polygon::clip_to_upper_hemisphere, computed from a's side as there).
fn crossing(base: vec3<f32>, a: vec3<f32>, b: vec3<f32>) -> vec3<f32> {
    let za = base.z + a.z;
    let t = za / (a.z - b.z);
    var p = a + (b - a) * t;
    p.z = -base.z;
    return p;
}

// (diffuse form factor, LTC specular integral) of light `i` at `p` in the frame (t1, t2, n):
// polylight::polygon::form_factor and transformed_form_factor(.., clip_horizon_first = true)
// (Heitz et al. 2016, eq. 11 on the clipped contours).
fn integrate_light(i: u32, p: vec3<f32>, t1: vec3<f32>, t2: vec3<f32>, n: vec3<f32>, m_inv: vec4<f32>) -> vec2<f32> {
    let count = min(lights[i].vertex_count, 16u);
    let two_sided = lights[i].two_sided != 0u;
    let centroid = lights[i].centroid;
    let normal = lights[i].normal;
    // One-sided and seen from behind or edge-on: exactly 0 (shade_point).
    if !two_sided && dot(p - (centroid + lights[i].offsets[0].xyz), normal) <= 0.0 {
        return vec2<f32>(0.0);
    }
    // The light's plane through the point, or its back: 0 (transformed_form_factor).
    let side = dot(p - centroid, normal);
    if side == 0.0 || (!two_sided && side < 0.0) {
        return vec2<f32>(0.0);
    }
    // Local coordinates; the largest coordinate rescales the polygon (every integral is
    // scale invariant) so squares of tiny or huge lights stay in range, as Polygon does.
    let c = centroid - p;
    let c_local = vec3<f32>(dot(c, t1), dot(c, t2), dot(c, n));
    var largest = 0.0;
    var above = false;
    for (var k = 0u; k < count; k++) {
        let o = lights[i].offsets[k].xyz;
        let v = c_local + vec3<f32>(dot(o, t1), dot(o, t2), dot(o, n));
        largest = max(largest, max(abs(v.x), max(abs(v.y), abs(v.z))));
        above = above || v.z > 0.0;
    }
    // Entirely below the horizon: exactly 0 (shade_point).
    if !above || !(largest > 0.0) {
        return vec2<f32>(0.0);
    }
    let inv = 1.0 / largest;
    // Seen from the origin, a light lit from its front is counter-clockwise: flip it.
    let orientation = select(1.0, -1.0, side > 0.0);
    let local = mat3x3<f32>(t1.x, t2.x, n.x, t1.y, t2.y, n.y, t1.z, t2.z, n.z) * inv;
    let base = c_local * inv;

    // (1) Horizon clip of the light (polylight::polygon::clip_to_upper_hemisphere).
    var m = 0u;
    let first = local * lights[i].offsets[0].xyz;
    var a = first;
    for (var k = 0u; k < count; k++) {
        let next = k + 1u;
        let b = select(local * lights[i].offsets[min(next, 15u)].xyz, first, next == count);
        let a_in = base.z + a.z >= 0.0;
        if a_in {
            contour[min(m, HORIZON_CAPACITY - 1u)] = a;
            m += 1u;
        }
        if a_in != (base.z + b.z >= 0.0) {
            contour[min(m, HORIZON_CAPACITY - 1u)] = crossing(base, a, b);
            m += 1u;
        }
        a = b;
    }
    m = min(m, HORIZON_CAPACITY);

    // (2) The horizon-clipped contour through M^-1, clipped to z >= 0 again.
    let specular_base = apply_m_inv(m_inv, base);
    var q = 0u;
    let s_first = apply_m_inv(m_inv, contour[0]);
    var sa = s_first;
    for (var j = 0u; j < m; j++) {
        let next = j + 1u;
        let sb = select(apply_m_inv(m_inv, contour[min(next, HORIZON_CAPACITY - 1u)]), s_first, next == m);
        let a_in = specular_base.z + sa.z >= 0.0;
        if a_in {
            contour[HORIZON_CAPACITY + min(q, SPECULAR_CAPACITY - 1u)] = sa;
            q += 1u;
        }
        if a_in != (specular_base.z + sb.z >= 0.0) {
            contour[HORIZON_CAPACITY + min(q, SPECULAR_CAPACITY - 1u)] = crossing(specular_base, sa, sb);
            q += 1u;
        }
        sa = sb;
    }
    q = min(q, SPECULAR_CAPACITY);

    // (3) Both closed contours' edge sums in one loop: edges 0..m of the diffuse contour, then
    // 0..q of the specular one (edge_z_from on base + offset, as in every stage above).
    var sums = vec2<f32>(0.0);
    for (var j = 0u; j < m + q; j++) {
        let specular = j >= m;
        let start = select(0u, HORIZON_CAPACITY, specular);
        let len = select(m, q, specular);
        let k = select(j, j - m, specular);
        let next = select(k + 1u, 0u, k + 1u == len);
        let r = contour[start + k];
        let e = contour[start + next] - r;
        let z = edge_z_from(select(base, specular_base, specular) + r, e);
        sums += select(vec2<f32>(z, 0.0), vec2<f32>(0.0, z), specular);
    }
    // Fewer than 3 points: no area, 0 (transformed_form_factor); no horizon contour, no specular.
    let diffuse = select(0.0, max(orientation * sums.x, 0.0), m >= 3u);
    let specular = select(0.0, max(orientation * sums.y, 0.0), m >= 3u && q >= 3u);
    return vec2<f32>(diffuse, specular);
}

// glam's DVec3::any_orthonormal_vector (Duff et al., "Building an Orthonormal Basis,
// Revisited", JCGT 6(1), 2017): the tangent at exactly normal incidence.
fn any_orthonormal(n: vec3<f32>) -> vec3<f32> {
    let s = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (s + n.z);
    return vec3<f32>(n.x * n.y * a, s + n.y * n.y * a, -n.y);
}

// shade_point: sum over lights of L_e (c_d E + S), E the diffuse form factor and
// S = I (f0 norm + (1 - f0) fresnel), in the frame T1 = normalize(V - N (N.V)), T2 = N x T1.
fn shade(p: vec3<f32>, normal: vec3<f32>, material: Material) -> vec3<f32> {
    let n = normalize(normal);
    let v = normalize(frame.eye - p);
    let cos_v = dot(n, v);
    if !(cos_v > 0.0) {
        return vec3<f32>(0.0);
    }
    var t1 = v - n * cos_v;
    let l = length(t1);
    if l > 0.0 {
        t1 = t1 / l;
    } else {
        t1 = any_orthonormal(n);
    }
    let t2 = cross(n, t1);
    let entry = ltc_lookup(material.roughness, cos_v);
    let specular_albedo = material.f0 * entry.norm + (vec3<f32>(1.0) - material.f0) * entry.fresnel;
    var radiance = vec3<f32>(0.0);
    for (var i = 0u; i < frame.light_count; i++) {
        let r = integrate_light(i, p, t1, t2, n, entry.m_inv);
        radiance += lights[i].radiance * (material.diffuse * r.x + specular_albedo * r.y);
    }
    return radiance;
}

// Inf or NaN, by the exponent bits (robust to compilers that assume finite floats).
fn not_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}

@fragment
fn fs_shade(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(pos.xy);
    let id = textureLoad(gbuffer_object, pixel, 0).x;
    if id == 0u {
        return vec4<f32>(0.0);
    }
    let normal_t = textureLoad(gbuffer_normal_t, pixel, 0);
    let p = frame.eye + camera_ray(pos.xy) * normal_t.w;
    let rgb = shade(p, normal_t.xyz, materials[objects[id - 1u].material]);
    if not_finite(rgb.x) || not_finite(rgb.y) || not_finite(rgb.z) {
        return vec4<f32>(0.0, 0.0, 0.0, -f32(id));
    }
    return vec4<f32>(rgb, f32(id));
}
