// The shading pass's own bindings (group 0, bindings 2-7; the frame and objects are in
// common.wgsl, shape lights in shape_lights.wesl, textured quads in texture.wesl).

import polylight::polygon::Light;

// glTF-style material as polylight_render::Material computes it. Host twin:
// gpu_types::MaterialData.
struct Material {
    diffuse: vec3<f32>,
    // Perceptual roughness sqrt(alpha), alpha clamped to Ggx::ALPHA_MIN: the table's u.
    roughness: f32,
    f0: vec3<f32>,
    pad0: f32,
}

@group(0) @binding(2) var<storage, read> materials: array<Material>;
@group(0) @binding(3) var<storage, read> lights: array<Light>;
// Layer 0: M^-1 (x, y, z, w); layer 1: (norm, fresnel, 0, 0). Linear, clamp to edge.
@group(0) @binding(4) var ltc_table: texture_2d_array<f32>;
@group(0) @binding(5) var ltc_sampler: sampler;
@group(0) @binding(6) var gbuffer_normal_t: texture_2d<f32>;
@group(0) @binding(7) var gbuffer_object: texture_2d<u32>;
