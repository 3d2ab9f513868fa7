// polylight::polygon: polygon lights in f32 (Heitz, Dupuy, Hill and Neubelt, "Real-Time
// Polygonal-Light Shading with Linearly Transformed Cosines", SIGGRAPH 2016): the light's
// storage format, its set-up at a shading point, horizon clipping and the edge integrals of
// the vector form factor (eq. 11). Pure functions, no bindings.

import package::table::apply_m_inv;

// A polygonal light of up to 16 vertices. Vertices are stored as offsets from the centroid
// (computed in f64), which keeps the polygon's shape exact in f32 far from the origin.
// Host twin: gpu_types::LightData.
struct Light {
    radiance: vec3<f32>,
    vertex_count: u32,
    normal: vec3<f32>,
    two_sided: u32,
    centroid: vec3<f32>,
    // 1 for a convex polygon (one exit and one entry per clip: integrate_convex), else 0.
    convex: u32,
    // The largest |offset|: with the centroid, a scale of the polygon without a vertex loop.
    radius: f32,
    pad0: u32,
    pad1: u32,
    pad2: u32,
    offsets: array<vec4<f32>, 16>,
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

// Edge a -> a + e's share of the vector form factor, (a x b) / |a x b| theta / (2 pi) (Heitz
// et al. 2016, eq. 11 before taking z), from the edge vector e: a x (a + e) = a x e, computed
// from an e that is accurate on its own (a difference of small offsets from a common base
// point), not from two nearly equal points. For a light of size s at distance d the edge terms
// are O(s/d) but their sum is O((s/d)^2): the rounding of the base (2^-24 d) is a translation
// of the whole contour, whose first-order part cancels, so the error stays relative to the sum.
fn edge_vector_fast_from(a: vec3<f32>, e: vec3<f32>) -> vec3<f32> {
    let b = a + e;
    // A point at the origin contributes nothing (normalize_or_zero in the f64 code).
    if !(dot(a, a) > 0.0 && dot(b, b) > 0.0) {
        return vec3<f32>(0.0);
    }
    let l = inverseSqrt(dot(a, a)) * inverseSqrt(dot(b, b));
    let c = cross(a, e) * l;
    return c * theta_over_sin_fast(dot(a, b) * l, dot(c, c));
}

// The edge's term of the integral: edge_vector_fast_from's z, the same operations (the driver
// drops the unused x and y after inlining).
fn edge_z_from(a: vec3<f32>, e: vec3<f32>) -> f32 {
    return edge_vector_fast_from(a, e).z;
}

// A polygon light's integrals at a point: the diffuse form factor and the LTC specular as a
// vector form factor of the clipped image, both oriented toward the emitting side and 0 where
// the light gives nothing. The specular's z is the LTC integral (not negative); its direction
// is what per-light shading (per_light.wgsl) maps back to the light's direction.
struct PolygonIntegrals {
    diffuse: f32,
    specular: vec3<f32>,
}

// The contour sums oriented (`orientation`: +1 or -1) and clamped, or zeros where `lit` is
// false.
fn polygon_integrals(lit: bool, orientation: f32, diffuse: f32, specular: vec3<f32>) -> PolygonIntegrals {
    let s = select(vec3<f32>(0.0), orientation * specular, lit);
    return PolygonIntegrals(select(0.0, max(orientation * diffuse, 0.0), lit), vec3<f32>(s.xy, max(s.z, 0.0)));
}

// Points of a contour are `base + r`: one base per stage (the light's centroid in the local
// frame, scaled; its image under M^-1) and small offsets r, so edge vectors r_j - r_i keep the
// light's shape exact to f32 rounding of its size, not its distance.
//
// Clipping without point lists. Sutherland-Hodgman against one plane through the origin gives
// the polygon's edges cut to the half-space, joined by closing segments that all lie on the line
// where the polygon's plane meets the clip plane (polylight::polygon::clip_to_upper_hemisphere
// explains why extra pieces cancel). The edge integral is additive along a line (collinear
// points project to one great circle), so the closing chain from each exit x to the next entry
// y equals the star [x -> o] + [o -> y] through any point o of that line; o is the first
// crossing met, so for a convex light (one exit, one entry) one star term is [o -> o] = 0 and
// the other is exactly Sutherland-Hodgman's closing edge. Each contour is then a sum of
// independent pieces: one loop with one copy of each piece's integral and no point arrays.
// (Measured on llvmpipe: a version with the clipped points compacted into function arrays was
// 1.5x slower than the nested streaming clippers it replaced, per-lane array indices being
// scatters and gathers there; this one is 1.2-1.4x faster than them.)

// The point where edge a -> b (offsets from `base`) crosses z = 0, with z set to exactly 0
// (polylight::polygon::clip_to_upper_hemisphere, computed from a's side as there).
fn crossing(base: vec3<f32>, a: vec3<f32>, b: vec3<f32>) -> vec3<f32> {
    let za = base.z + a.z;
    let t = za / (a.z - b.z);
    var p = a + (b - a) * t;
    p.z = -base.z;
    return p;
}

// Convex lights: one exit and one entry per clip, so each clip's closing chain is a single
// segment from the exit to the entry, and both contours cost 2 N + 3 edge integrals whether
// or not a clip cuts (no branch: the SIMD lanes of a block never diverge). Stage 1 cuts each
// edge to the horizon (diffuse piece) and records the exit x1 and entry y1; stage 2 takes each
// stage-1 piece, and the closing segment [x1 -> y1], through M^-1, cuts it to z >= 0 (specular
// piece) and records its own exit x2 and entry y2, closed by [x2 -> y2]. The same
// Sutherland-Hodgman contours as integrate_light, without star terms.

// Stage 2 so far: the specular sum (a vector form factor) and the exit and entry of z >= 0 (offsets from
// specular_base) with whether each was found.
struct Stage2 {
    sum: vec3<f32>,
    exit: vec3<f32>,
    entry: vec3<f32>,
    found_exit: bool,
    found_entry: bool,
}

// Adds the stage-1 piece base + r0 -> base + r1 (if `on`) to stage 2.
fn stage2_piece(s: Stage2, on: bool, specular_base: vec3<f32>, m_inv: vec4<f32>, r0: vec3<f32>, r1: vec3<f32>) -> Stage2 {
    var out = s;
    let s0 = apply_m_inv(m_inv, r0);
    let s1 = apply_m_inv(m_inv, r1);
    let s0_in = specular_base.z + s0.z >= 0.0;
    let s1_in = specular_base.z + s1.z >= 0.0;
    let y = crossing(specular_base, s0, s1);
    let u0 = select(y, s0, s0_in);
    let u1 = select(y, s1, s1_in);
    out.sum += select(vec3<f32>(0.0), edge_vector_fast_from(specular_base + u0, u1 - u0), on && (s0_in || s1_in));
    let exits = on && s0_in && !s1_in;
    let enters = on && !s0_in && s1_in;
    out.exit = select(out.exit, y, exits);
    out.found_exit = out.found_exit || exits;
    out.entry = select(out.entry, y, enters);
    out.found_entry = out.found_entry || enters;
    return out;
}

// A light's set-up at p in the frame (t1, t2, n), shared by integrate_convex,
// integrate_sphere_approximation and textured_response (the fields of a Light, passed one by
// one so that no whole Light, offsets and all, is loaded).
struct LightSetup {
    // false for a one-sided light seen from behind or edge-on (shade_point's zeros). The light's
    // plane through p also gives false.
    lit: bool,
    // dot(p - centroid, normal): its sign orients the contour.
    side: f32,
    // The scale: the centroid's largest local coordinate plus the light's radius.
    largest: f32,
    // World offsets from the centroid to local coordinates, divided by `largest`.
    local: mat3x3<f32>,
    // The centroid relative to p, local, divided by `largest`; and its image under M^-1.
    base: vec3<f32>,
    specular_base: vec3<f32>,
}

// Every vertex is within `radius` of the centroid: the polygon scaled by 1 / largest lies in a
// box of half-side about 1 to 2, as with the largest coordinate (integrals are scale
// invariant), without a loop over the vertices first.
fn light_setup(two_sided: bool, centroid: vec3<f32>, normal: vec3<f32>, first_offset: vec3<f32>, radius: f32, p: vec3<f32>, t1: vec3<f32>, t2: vec3<f32>, n: vec3<f32>, m_inv: vec4<f32>) -> LightSetup {
    let side = dot(p - centroid, normal);
    var lit = two_sided || dot(p - (centroid + first_offset), normal) > 0.0;
    lit = lit && side != 0.0 && (two_sided || side > 0.0);
    let c = centroid - p;
    let c_local = vec3<f32>(dot(c, t1), dot(c, t2), dot(c, n));
    let largest = max(abs(c_local.x), max(abs(c_local.y), abs(c_local.z))) + radius;
    let inv = 1.0 / largest;
    let local = mat3x3<f32>(t1.x, t2.x, n.x, t1.y, t2.y, n.y, t1.z, t2.z, n.z) * inv;
    let base = c_local * inv;
    return LightSetup(lit, side, largest, local, base, apply_m_inv(m_inv, base));
}

// The convex clipper over a light's edges, shared by every convex path (polygon lights and
// textured quads) and by convex_integrals below: start with convex_clip_start, feed each edge
// a -> b (consecutive vertices, times the set-up's `local`, so offsets from its `base`) to
// convex_clip_edge, then close both stages with convex_clip_finish. With `vector` true the
// diffuse contour is summed as a vector form factor (its z the form factor, its direction what
// a textured quad's fetch needs); with `vector` false (a literal at the call) only its z, x and
// y staying the constant 0, so that no vec3 is carried through the loop (on llvmpipe that
// carry is what made the polygon path slower than its scalar sum).
struct ConvexClip {
    diffuse: vec3<f32>,
    // Sutherland-Hodgman's point count of the horizon-clipped contour (the 3-point rule).
    points: u32,
    // The horizon's exit and entry (offsets from base), with whether each was found.
    x1: vec3<f32>,
    y1: vec3<f32>,
    found_x1: bool,
    found_y1: bool,
    stage2: Stage2,
}

fn convex_clip_start() -> ConvexClip {
    return ConvexClip(vec3<f32>(0.0), 0u, vec3<f32>(0.0), vec3<f32>(0.0), false, false, Stage2(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), false, false));
}

// The diffuse sum plus the piece d where `on`: the whole vector, or its z alone (x, y = 0).
fn convex_diffuse_add(sum: vec3<f32>, on: bool, d: vec3<f32>, vector: bool) -> vec3<f32> {
    let z = sum.z + select(0.0, d.z, on);
    return select(vec3<f32>(0.0, 0.0, z), sum + select(vec3<f32>(0.0), d, on), vector);
}

// Edge a -> b: cut to the horizon (diffuse piece, exit and entry), then stage 2.
fn convex_clip_edge(c: ConvexClip, setup: LightSetup, m_inv: vec4<f32>, a: vec3<f32>, b: vec3<f32>, vector: bool) -> ConvexClip {
    var out = c;
    let base = setup.base;
    let a_in = base.z + a.z >= 0.0;
    let b_in = base.z + b.z >= 0.0;
    let x = crossing(base, a, b);
    let r0 = select(x, a, a_in);
    let r1 = select(x, b, b_in);
    let on = a_in || b_in;
    out.points += u32(a_in) + u32(a_in != b_in);
    out.diffuse = convex_diffuse_add(out.diffuse, on, edge_vector_fast_from(base + r0, r1 - r0), vector);
    out.x1 = select(out.x1, x, a_in && !b_in);
    out.found_x1 = out.found_x1 || (a_in && !b_in);
    out.y1 = select(out.y1, x, b_in && !a_in);
    out.found_y1 = out.found_y1 || (b_in && !a_in);
    out.stage2 = stage2_piece(out.stage2, on, setup.specular_base, m_inv, r0, r1);
    return out;
}

// A convex light's contour sums as wound: the diffuse and LTC specular vector form factors
// (times `orientation`, their z are the integrals before clamping), the orientation toward the
// emitting side (+1 or -1) and whether the light gives anything (`lit`: seen from its lit
// side, at least 3 horizon points).
struct ConvexSums {
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    orientation: f32,
    lit: bool,
}

// The horizon's closing segment, in both stages, then stage 2's own closing segment. Seen from
// the origin, a light lit from its front is counter-clockwise: orientation -1. Fewer than 3 horizon
// points: no area, not lit (transformed_form_factor); lights entirely below the horizon have
// none.
fn convex_clip_finish(c: ConvexClip, setup: LightSetup, m_inv: vec4<f32>, vector: bool) -> ConvexSums {
    let base = setup.base;
    let specular_base = setup.specular_base;
    let closes = c.found_x1 && c.found_y1;
    let diffuse = convex_diffuse_add(c.diffuse, closes, edge_vector_fast_from(base + c.x1, c.y1 - c.x1), vector);
    let stage2 = stage2_piece(c.stage2, closes, specular_base, m_inv, c.x1, c.y1);
    let x2 = stage2.exit;
    let y2 = stage2.entry;
    let specular = stage2.sum
        + select(vec3<f32>(0.0), edge_vector_fast_from(specular_base + x2, y2 - x2), stage2.found_exit && stage2.found_entry);
    let orientation = select(1.0, -1.0, setup.side > 0.0);
    return ConvexSums(diffuse, specular, orientation, setup.lit && c.points >= 3u && setup.largest > 0.0);
}

// The diffuse form factor and LTC specular (PolygonIntegrals) of a convex `light` at p in the
// frame (t1, t2, n), m_inv the table's M^-1 (ltc_lookup): polylight::polygon::form_factor and
// transformed_form_factor(.., clip_horizon_first = true) (Heitz et al. 2016, eq. 11, on the
// contour clipped to the horizon, then through M^-1 and clipped again), with 2 N + 3 edge
// integrals whether or not a clip cuts. The entry point for a user's own light buffer; the
// renderer runs the same clipper on its storage buffer without copying a whole Light.
fn convex_integrals(light: Light, p: vec3<f32>, t1: vec3<f32>, t2: vec3<f32>, n: vec3<f32>, m_inv: vec4<f32>) -> PolygonIntegrals {
    let count = min(light.vertex_count, 16u);
    let setup = light_setup(light.two_sided != 0u, light.centroid, light.normal, light.offsets[0].xyz, light.radius, p, t1, t2, n, m_inv);
    var clip = convex_clip_start();
    var a = setup.local * light.offsets[0].xyz;
    // Do-while: a light has at least 3 vertices.
    var k = 0u;
    loop {
        let b = setup.local * light.offsets[select(k + 1u, 0u, k + 1u == count)].xyz;
        clip = convex_clip_edge(clip, setup, m_inv, a, b, false);
        a = b;
        continuing {
            k++;
            break if k >= count;
        }
    }
    let sums = convex_clip_finish(clip, setup, m_inv, false);
    return polygon_integrals(sums.lit, sums.orientation, sums.diffuse.z, sums.specular);
}
