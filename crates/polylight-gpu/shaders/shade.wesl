// Pass 2, shading: one full-screen triangle; each pixel casts its ray against the analytic
// objects (hit.wgsl), starting from the mesh G-buffer when there are meshes, and sums the LTC
// specular and diffuse of every light at the nearest hit, the same math as polylight_render::shade_point
// (f64 there, f32 here, with the rational edge integral instead of atan2).
// Output: Rgba32Float, rgb = linear radiance, a = object index + 1 (0: nothing hit), negated
// when the radiance was not finite (then rgb = 0) so the host can count those pixels.

import package::common::{frame, objects, camera_ray};
import polylight::float::not_finite;
import package::hit::{F32_MAX, Hit, SHADE_BOXES, SHADE_PLANES, SHADE_SPHERES, cast_analytic};
import package::shade_bindings::{Material, gbuffer_normal_t, gbuffer_object, lights, ltc_sampler, ltc_table, materials};
import package::shape_lights::{SHADE_ELLIPSE_LIGHTS, SHADE_SPHERE_LIGHTS, SHADE_TUBE_LIGHTS, shade_shape_lights};
import package::sphere_approximation::shade_sphere_approximation;
import package::texture::shade_textured_lights;
import polylight::frame::shading_frame;
import polylight::per_light::{light_specular, per_light_lobe};
import polylight::polygon::{PolygonIntegrals, convex_clip_edge, convex_clip_finish, convex_clip_start, crossing, edge_vector_fast_from, edge_z_from, light_setup, polygon_integrals};
import polylight::table::{apply_m_inv, ltc_lookup};


@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

// The contour sums of a light that neither clip cuts, signed as wound (diffuse; specular as a
// vector): the same edges as the clipping path below, from the same base + offset form,
// without its selects.
fn unclipped_integrals(
    i: u32,
    count: u32,
    base: vec3<f32>,
    inv: f32,
    t1: vec3<f32>,
    t2: vec3<f32>,
    n: vec3<f32>,
    m_inv: vec4<f32>,
) -> PolygonIntegrals {
    let local = mat3x3<f32>(t1.x, t2.x, n.x, t1.y, t2.y, n.y, t1.z, t2.z, n.z) * inv;
    let specular_base = apply_m_inv(m_inv, base);
    var sum = PolygonIntegrals(0.0, vec3<f32>(0.0));
    var o = local * lights[i].offsets[0].xyz;
    for (var k = 0u; k < count; k++) {
        let next = local * lights[i].offsets[(k + 1u) % count].xyz;
        let e = next - o;
        sum.diffuse += edge_z_from(base + o, e);
        sum.specular += edge_vector_fast_from(specular_base + apply_m_inv(m_inv, o), apply_m_inv(m_inv, e));
        o = next;
    }
    return sum;
}

// The diffuse form factor and LTC specular (PolygonIntegrals) of light `i` at `p` in the frame (t1, t2, n):
// polylight::polygon::form_factor and transformed_form_factor(.., clip_horizon_first = true)
// (Heitz et al. 2016, eq. 11, on the contour clipped to the horizon, then through M^-1 and
// clipped again). No early return: one exit, so the light loop has no divergent exit.
fn integrate_light(i: u32, p: vec3<f32>, t1: vec3<f32>, t2: vec3<f32>, n: vec3<f32>, m_inv: vec4<f32>) -> PolygonIntegrals {
    let count = min(lights[i].vertex_count, 16u);
    let two_sided = lights[i].two_sided != 0u;
    let centroid = lights[i].centroid;
    let normal = lights[i].normal;
    let side = dot(p - centroid, normal);
    // One-sided and seen from behind or edge-on: exactly 0 (shade_point). The light's plane
    // through the point, or its back: 0 (transformed_form_factor).
    var lit = two_sided || dot(p - (centroid + lights[i].offsets[0].xyz), normal) > 0.0;
    lit = lit && side != 0.0 && (two_sided || side > 0.0);
    // Local coordinates; the largest coordinate rescales the polygon (every integral is
    // scale invariant) so squares of tiny or huge lights stay in range, as Polygon does.
    let c = centroid - p;
    let c_local = vec3<f32>(dot(c, t1), dot(c, t2), dot(c, n));
    var largest = 0.0;
    var above = false;
    var lowest = 1.0;
    for (var k = 0u; k < count; k++) {
        let o = lights[i].offsets[k].xyz;
        let v = c_local + vec3<f32>(dot(o, t1), dot(o, t2), dot(o, n));
        largest = max(largest, max(abs(v.x), max(abs(v.y), abs(v.z))));
        above = above || v.z > 0.0;
        lowest = min(lowest, min(v.z, apply_m_inv(m_inv, v).z));
    }
    // Entirely below the horizon: exactly 0 (shade_point).
    lit = lit && above && largest > 0.0;
    var result = PolygonIntegrals(0.0, vec3<f32>(0.0));
    // Seen from the origin, a light lit from its front is counter-clockwise: flip it.
    let orientation = select(1.0, -1.0, side > 0.0);
    let inv = 1.0 / largest;
    if lit && lowest >= 0.0 {
        // Neither clip cuts anything (the usual case): both contours are the polygon itself.
        let sums = unclipped_integrals(i, count, c_local * inv, inv, t1, t2, n, m_inv);
        result = polygon_integrals(true, orientation, sums.diffuse, sums.specular);
    } else if lit {
        let local = mat3x3<f32>(t1.x, t2.x, n.x, t1.y, t2.y, n.y, t1.z, t2.z, n.z) * inv;
        let base = c_local * inv;
        let specular_base = apply_m_inv(m_inv, base);
        // Horizon-clipped point count (Sutherland-Hodgman's), for the 3-point rule.
        var points = 0u;
        var o = vec3<f32>(0.0);
        var o_found = false;
        var o2 = vec3<f32>(0.0);
        var o2_found = false;
        var diffuse_sum = 0.0;
        var specular_sum = vec3<f32>(0.0);
        // Piece 2k: edge k cut to the horizon; piece 2k + 1: its star term, if it crosses.
        for (var j = 0u; j < 2u * count; j++) {
            let k = j >> 1u;
            let star = (j & 1u) == 1u;
            let a = local * lights[i].offsets[k].xyz;
            let b = local * lights[i].offsets[select(k + 1u, 0u, k + 1u == count)].xyz;
            let a_in = base.z + a.z >= 0.0;
            let b_in = base.z + b.z >= 0.0;
            let crosses = a_in != b_in;
            let x = crossing(base, a, b);
            if star {
                points += u32(a_in) + u32(crosses);
                if crosses && !o_found {
                    o = x;
                    o_found = true;
                }
            }
            // The piece r0 -> r1 in the horizon stage and whether it exists.
            let r0 = select(select(x, a, a_in), select(x, o, b_in), star);
            let r1 = select(select(x, b, b_in), select(o, x, b_in), star);
            let on = select(a_in || b_in, crosses, star);
            // Through M^-1, cut to z >= 0, plus its own star term through o2.
            let s0 = apply_m_inv(m_inv, r0);
            let s1 = apply_m_inv(m_inv, r1);
            let s0_in = specular_base.z + s0.z >= 0.0;
            let s1_in = specular_base.z + s1.z >= 0.0;
            let s_crosses = on && s0_in != s1_in;
            let y = crossing(specular_base, s0, s1);
            if s_crosses && !o2_found {
                o2 = y;
                o2_found = true;
            }
            let u0 = select(y, s0, s0_in);
            let u1 = select(y, s1, s1_in);
            let w0 = select(y, o2, s1_in);
            let w1 = select(o2, y, s1_in);
            let diffuse = edge_z_from(base + r0, r1 - r0);
            let cut = edge_vector_fast_from(specular_base + u0, u1 - u0);
            let closing = edge_vector_fast_from(specular_base + w0, w1 - w0);
            diffuse_sum += select(0.0, diffuse, on);
            specular_sum += select(vec3<f32>(0.0), cut, on && (s0_in || s1_in)) + select(vec3<f32>(0.0), closing, s_crosses);
        }
        // Fewer than 3 horizon points: no area, 0 (transformed_form_factor).
        result = polygon_integrals(points >= 3u, orientation, diffuse_sum, specular_sum);
    }
    return result;
}


// integrate_light for a convex light (same conventions and zeros), with the polygon scaled by
// its centroid distance plus radius instead of a loop over its vertices (light_setup), by
// polylight-wgsl's convex clipper (polylight::polygon::convex_integrals' loop, on the light
// buffer, reading only the vertices it uses).
fn integrate_convex(i: u32, p: vec3<f32>, t1: vec3<f32>, t2: vec3<f32>, n: vec3<f32>, m_inv: vec4<f32>) -> PolygonIntegrals {
    let count = min(lights[i].vertex_count, 16u);
    let setup = light_setup(lights[i].two_sided != 0u, lights[i].centroid, lights[i].normal, lights[i].offsets[0].xyz, lights[i].radius, p, t1, t2, n, m_inv);
    var clip = convex_clip_start();
    var a = setup.local * lights[i].offsets[0].xyz;
    // Do-while: a light has at least 3 vertices.
    var k = 0u;
    loop {
        let b = setup.local * lights[i].offsets[select(k + 1u, 0u, k + 1u == count)].xyz;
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

// Pipeline-overridable switches (`crate::renderer::ShadeVariant`, `crate::shaders::SHADE_OVERRIDES`):
// false compiles the block out. Each is true only when the frame has such lights or objects (or
// the sphere mode), so a block's own runtime condition stays the truth and a variant never
// changes a result. llvmpipe runs every block whatever its condition (a loop's body at least
// once): measured at 1080p, the 0-light pass took 6x as long with every block compiled in.
override SHADE_TEXTURED_LIGHTS: bool = true;
override SHADE_SPHERE_APPROXIMATION: bool = true;
override SHADE_CONVEX_LIGHTS: bool = true;
override SHADE_GENERAL_LIGHTS: bool = true;
override SHADE_MESHES: bool = true;

// shade_point: sum over lights of L_e (c_d E + S), E the diffuse form factor and
// S = I (f0 norm + (1 - f0) fresnel), in the frame T1 = normalize(V - N (N.V)), T2 = N x T1.
fn shade(p: vec3<f32>, normal: vec3<f32>, material: Material) -> vec3<f32> {
    let n = normalize(normal);
    let v = normalize(frame.eye - p);
    let cos_v = dot(n, v);
    if !(cos_v > 0.0) {
        return vec3<f32>(0.0);
    }
    // The same n.v again (one value after inlining).
    let local_frame = shading_frame(n, v);
    let t1 = local_frame.t1;
    let t2 = local_frame.t2;
    let l = local_frame.sin_v;
    let entry = ltc_lookup(ltc_table, ltc_sampler, material.roughness, cos_v);
    let specular_albedo = material.f0 * entry.norm + (vec3<f32>(1.0) - material.f0) * entry.fresnel;
    // Per-light specular (per_light.wgsl) for the clipped polygon lights below, when compiled in.
    let alpha = material.roughness * material.roughness;
    let lobe = per_light_lobe(entry, alpha * alpha, vec3<f32>(l, 0.0, cos_v));
    var radiance = vec3<f32>(0.0);
    // Shape lights (shape_lights.wgsl); with Frame.horizon = 1 polygon lights by the sphere
    // approximation (sphere_approximation.wgsl) instead of the clipping loops below.
    // Each block is compiled only into the pipelines of frames that need it (the SHADE_*
    // overrides above).
    if SHADE_TUBE_LIGHTS || SHADE_ELLIPSE_LIGHTS || SHADE_SPHERE_LIGHTS {
        radiance += shade_shape_lights(p, t1, t2, n, entry.m_inv, material.diffuse, specular_albedo);
    }
    // Textured quads (texture.wgsl), always clipped (polylight::texture::shade_textured).
    if SHADE_TEXTURED_LIGHTS {
        radiance += shade_textured_lights(p, t1, t2, n, entry.m_inv, material.diffuse, specular_albedo);
    }
    if SHADE_SPHERE_APPROXIMATION && frame.horizon != 0u {
        radiance += shade_sphere_approximation(p, t1, t2, n, entry.m_inv, material.diffuse, specular_albedo);
    }
    // Convex lights, then the others: one loop each, no branch in either body (see
    // cast_analytic for why), do-while form, skipped when empty.
    if SHADE_CONVEX_LIGHTS && frame.convex_lights > 0u && frame.horizon == 0u {
        var i = 0u;
        loop {
            let r = integrate_convex(i, p, t1, t2, n, entry.m_inv);
            radiance += lights[i].radiance * (material.diffuse * r.diffuse + light_specular(lobe, r.specular, material.f0, specular_albedo));
            continuing {
                i++;
                break if i >= frame.convex_lights;
            }
        }
    }
    if SHADE_GENERAL_LIGHTS && frame.light_count > frame.convex_lights && frame.horizon == 0u {
        var i = frame.convex_lights;
        loop {
            let r = integrate_light(i, p, t1, t2, n, entry.m_inv);
            radiance += lights[i].radiance * (material.diffuse * r.diffuse + light_specular(lobe, r.specular, material.f0, specular_albedo));
            continuing {
                i++;
                break if i >= frame.light_count;
            }
        }
    }
    return radiance;
}

@fragment
fn fs_shade(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let dir = camera_ray(pos.xy);
    var start = Hit(vec3<f32>(0.0), F32_MAX, 0u, 0xffffffffu);
    if SHADE_MESHES && frame.mesh_pass != 0u {
        let pixel = vec2<i32>(pos.xy);
        let id = textureLoad(gbuffer_object, pixel, 0).x;
        if id != 0u {
            let normal_t = textureLoad(gbuffer_normal_t, pixel, 0);
            start = Hit(normal_t.xyz, normal_t.w, id, objects[id - 1u].index);
        }
    }
    let hit = cast_analytic(dir, start);
    // Every pixel is written (no clear needed): nothing hit is 0.
    var out = vec4<f32>(0.0);
    if hit.id != 0u {
        let p = frame.eye + dir * hit.t;
        let rgb = shade(p, hit.normal, materials[objects[hit.id - 1u].material]);
        let code = f32(hit.index + 1u);
        out = vec4<f32>(rgb, code);
        if not_finite(rgb.x) || not_finite(rgb.y) || not_finite(rgb.z) {
            out = vec4<f32>(0.0, 0.0, 0.0, -code);
        }
    }
    return out;
}
