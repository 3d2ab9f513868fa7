// Polygon lights by the sphere approximation instead of clipping (Frame.horizon = 1):
// polylight-wgsl's sphere_approximation module (polylight::horizon::
// transformed_sphere_form_factor, i.e. SpecularLobe::integrate_with(..,
// Horizon::SphereApproximation) and shade_with's diffuse) over the light buffer.

import package::common::frame;
import package::shade_bindings::lights;
import polylight::polygon::light_setup;
import polylight::sphere_approximation::{sphere_approximation_edge, sphere_approximation_finish, sphere_approximation_start};

// (diffuse, specular) of light i at p in the frame (t1, t2, n): sphere_approximation_integrals'
// loop on the light buffer, reading only the vertices it uses.
fn integrate_sphere_approximation(i: u32, p: vec3<f32>, t1: vec3<f32>, t2: vec3<f32>, n: vec3<f32>, m_inv: vec4<f32>) -> vec2<f32> {
    let count = min(lights[i].vertex_count, 16u);
    // Scaled as integrate_convex scales it (light_setup).
    let setup = light_setup(lights[i].two_sided != 0u, lights[i].centroid, lights[i].normal, lights[i].offsets[0].xyz, lights[i].radius, p, t1, t2, n, m_inv);
    var s = sphere_approximation_start();
    var o = setup.local * lights[i].offsets[0].xyz;
    // Do-while: a light has at least 3 vertices. No integer modulo (scalarised on SIMD CPUs).
    var k = 0u;
    loop {
        let next = setup.local * lights[i].offsets[select(k + 1u, 0u, k + 1u == count)].xyz;
        s = sphere_approximation_edge(s, setup, m_inv, o, next);
        o = next;
        continuing {
            k++;
            break if k >= count;
        }
    }
    return sphere_approximation_finish(s, setup);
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
