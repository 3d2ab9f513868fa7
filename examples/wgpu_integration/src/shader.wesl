// The example's own shader: a vertex stage for its mesh and a fragment stage that shades
// each point by one quad light and one tube light with polylight's modules.
import polylight::table::ltc_lookup;
import polylight::frame::shading_frame;
import polylight::polygon::{Light, convex_integrals};
import polylight::shapes::{ShapeLight, shape_clamp, tube_integrate};

// Host twin: `Uniforms` in lib.rs.
struct Uniforms {
    view_proj: mat4x4<f32>,
    eye: vec3<f32>,
    roughness: f32,
    f0: f32,
    quad: Light,
    tube: ShapeLight,
}

@group(0) @binding(0) var ltc_table: texture_2d_array<f32>;
@group(0) @binding(1) var ltc_sampler: sampler;
@group(0) @binding(2) var<uniform> u: Uniforms;

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec3<f32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>, @location(2) colour: vec3<f32>) -> Varyings {
    return Varyings(u.view_proj * vec4<f32>(position, 1.0), position, normal, colour);
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    let p = in.position;
    let n = normalize(in.normal);
    // The local frame (t1, t2, n) with the view in the t1-n plane, then one table lookup.
    let f = shading_frame(n, normalize(u.eye - p));
    let entry = ltc_lookup(ltc_table, ltc_sampler, u.roughness, f.cos_v);
    let specular_albedo = u.f0 * entry.norm + (1.0 - u.f0) * entry.fresnel;
    // The quad: clipped to the horizon, diffuse form factor and LTC specular (its z).
    let quad = convex_integrals(u.quad, p, f.t1, f.t2, n, entry.m_inv);
    var rgb = u.quad.radiance * (in.colour * quad.diffuse + specular_albedo * quad.specular.z);
    // The tube, in local coordinates: M^-1 for the specular, the identity for the diffuse.
    let q = entry.m_inv;
    let m_inv = mat3x3<f32>(vec3(q.x, 0.0, q.y), vec3(0.0, 1.0, 0.0), vec3(q.z, 0.0, q.w));
    let to_local = transpose(mat3x3<f32>(f.t1, f.t2, n));
    let p0 = to_local * (u.tube.a - p);
    let p1 = p0 + to_local * u.tube.b;
    let identity = mat3x3<f32>(vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0), vec3(0.0, 0.0, 1.0));
    let specular = shape_clamp(tube_integrate(p0, p1, u.tube.radius, m_inv));
    let diffuse = shape_clamp(tube_integrate(p0, p1, u.tube.radius, identity));
    rgb += u.tube.radiance * (in.colour * diffuse + specular_albedo * specular);
    return vec4<f32>(rgb, 1.0);
}
