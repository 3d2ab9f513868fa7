// Polygon lights by the sphere approximation instead of clipping (Frame.horizon = 1):
// polylight::horizon::transformed_sphere_form_factor, i.e. SpecularLobe::integrate_with(..,
// Horizon::SphereApproximation) and shade_with's diffuse. Uses shade.wgsl's light buffer and
// horizon.wgsl's edge_vector_from and sphere_form_factor.

import package::common::frame;
import package::shade_bindings::lights;
import polylight::table::apply_m_inv;
import polylight::polygon::light_setup;
import polylight::horizon::{edge_vector_from, sphere_form_factor};

// (diffuse, specular) of light i at p in the frame (t1, t2, n): the unclipped polygon's vector
// form factor, under I and under M^-1, oriented toward the emitting side, through
// sphere_form_factor (Heitz and Hill 2017's clipless horizon; horizon.wgsl). Same zeros as
// integrate_light: a one-sided light seen from behind or edge-on, and a light with no vertex
// above the horizon (shade_point's early-outs), give exactly 0.
fn integrate_sphere_approximation(i: u32, p: vec3<f32>, t1: vec3<f32>, t2: vec3<f32>, n: vec3<f32>, m_inv: vec4<f32>) -> vec2<f32> {
    let count = min(lights[i].vertex_count, 16u);
    // Scaled as integrate_convex scales it (shade.wgsl's light_setup).
    let setup = light_setup(lights[i].two_sided != 0u, lights[i].centroid, lights[i].normal, lights[i].offsets[0].xyz, lights[i].radius, p, t1, t2, n, m_inv);
    var lit = setup.lit;
    let side = setup.side;
    let largest = setup.largest;
    let local = setup.local;
    let base = setup.base;
    let specular_base = setup.specular_base;
    var diffuse = vec3<f32>(0.0);
    var specular = vec3<f32>(0.0);
    var above = false;
    var o = local * lights[i].offsets[0].xyz;
    // Do-while: a light has at least 3 vertices. No integer modulo (scalarised on SIMD CPUs).
    var k = 0u;
    loop {
        let next = local * lights[i].offsets[select(k + 1u, 0u, k + 1u == count)].xyz;
        let e = next - o;
        above = above || base.z + o.z > 0.0;
        diffuse += edge_vector_from(base + o, e);
        specular += edge_vector_from(specular_base + apply_m_inv(m_inv, o), apply_m_inv(m_inv, e));
        o = next;
        continuing {
            k++;
            break if k >= count;
        }
    }
    lit = lit && above && largest > 0.0;
    // Seen from the origin, a light lit from its front is counter-clockwise: flip it.
    let orientation = select(1.0, -1.0, side > 0.0);
    let result = vec2<f32>(sphere_form_factor(orientation * diffuse), sphere_form_factor(orientation * specular));
    return select(vec2<f32>(0.0), result, lit);
}

// Sum over polygon lights of L_e (c_d E + S) with the sphere approximation.
fn shade_sphere_approximation(
    p: vec3<f32>,
    t1: vec3<f32>,
    t2: vec3<f32>,
    n: vec3<f32>,
    m_inv: vec4<f32>,
    diffuse: vec3<f32>,
    specular_albedo: vec3<f32>,
) -> vec3<f32> {
    var radiance = vec3<f32>(0.0);
    // Do-while, skipped when empty (shade's loops explain why).
    if frame.light_count > 0u {
        var i = 0u;
        loop {
            let r = integrate_sphere_approximation(i, p, t1, t2, n, m_inv);
            radiance += lights[i].radiance * (diffuse * r.x + specular_albedo * r.y);
            continuing {
                i++;
                break if i >= frame.light_count;
            }
        }
    }
    return radiance;
}
