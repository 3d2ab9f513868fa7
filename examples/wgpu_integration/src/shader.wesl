// The example's shader: its own mesh, camera and lights; polylight's modules do the shading.
import polylight::table::{ltc_lookup, ltc_matrix};
import polylight::frame::{frame_to_local, shading_frame};
import polylight::polygon::{Light, convex_integrals};
import polylight::shapes::{ShapeLight, tube_light_integrals};

// Host twin: `Uniforms` in lib.rs.
struct Uniforms { view_proj: mat4x4<f32>, eye: vec3<f32>, roughness: f32, f0: vec4<f32>, quad: Light, tube: ShapeLight }

@group(0) @binding(0) var ltc_table: texture_2d_array<f32>;
@group(0) @binding(1) var ltc_sampler: sampler;
@group(0) @binding(2) var<uniform> u: Uniforms;

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) p: vec3<f32>, @location(1) n: vec3<f32>, @location(2) colour: vec3<f32>,
}

@vertex
fn vs_main(@location(0) p: vec3<f32>, @location(1) n: vec3<f32>, @location(2) colour: vec3<f32>) -> Varyings {
    return Varyings(u.view_proj * vec4<f32>(p, 1.0), p, n, colour);
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    let p = in.p;
    let n = normalize(in.n);
    // The local frame (t1, t2, n), the view in the t1-n plane; one table lookup for both lights.
    let f = shading_frame(n, normalize(u.eye - p));
    let entry = ltc_lookup(ltc_table, ltc_sampler, u.roughness, f.cos_v);
    let specular_albedo = u.f0.x * entry.norm + (1.0 - u.f0.x) * entry.fresnel;
    // The quad, clipped to the horizon: its diffuse form factor and LTC specular (the z).
    let quad = convex_integrals(u.quad, p, f.t1, f.t2, n, entry.m_inv);
    var rgb = u.quad.radiance * (in.colour * quad.diffuse + specular_albedo * quad.specular.z);
    // The tube: its diffuse form factor and LTC specular.
    let tube = tube_light_integrals(u.tube, p, frame_to_local(f.t1, f.t2, n), ltc_matrix(entry.m_inv));
    rgb += u.tube.radiance * (in.colour * tube.diffuse + specular_albedo * tube.specular);
    return vec4<f32>(rgb, 1.0);
}
