// Pass 1, mesh visibility (only drawn when the scene has meshes): rasterise the mesh
// triangles and keep the nearest with a depth test on frag_depth = 1 / (1 + t) (compare
// Greater, cleared to 0), t the distance from the eye. The analytic primitives are not drawn
// here: the shading pass casts each pixel's ray against them exactly (hit.wgsl).
// Output: G-buffer (world normal, t) and object index + 1 (0 = no mesh hit).

import package::common::{frame, camera_ray};

// Clip-space near plane (world units). Only triangles closer than this to the eye are
// clipped; the depth itself comes from the ray distance t.
const NEAR: f32 = 1e-4;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) object: u32,
    @location(2) normal: vec3<f32>,
    @location(3) face_normal: vec3<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) object: u32,
    @location(1) world: vec3<f32>,
    @location(2) normal: vec3<f32>,
    @location(3) @interpolate(flat) face_normal: vec3<f32>,
}

struct GBuffer {
    @location(0) normal_t: vec4<f32>,
    @location(1) object: u32,
    @builtin(frag_depth) depth: f32,
}

// The camera's perspective with the same axes as camera_ray: x / (z tan(fov/2) aspect) maps
// to NDC x, so pixel centres see exactly the rays the fragment recomputes.
@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let rel = v.position - frame.eye;
    let x = dot(rel, frame.right);
    let y = dot(rel, frame.up);
    let z = dot(rel, frame.forward);
    var out: VertexOut;
    out.clip = vec4<f32>(x / (frame.tan_half_fov * (frame.width / frame.height)), y / frame.tan_half_fov, NEAR, z);
    out.object = v.object;
    out.world = v.position;
    out.normal = v.normal;
    out.face_normal = v.face_normal;
    return out;
}

// Triangles: the rasterised point and the interpolated normal. Meshes are two-sided
// (intersect.rs mesh_bvh): the geometric normal turns to face the ray and the shading normal
// to its side.
@fragment
fn fs_main(in: VertexOut) -> GBuffer {
    let dir = camera_ray(in.clip.xy);
    let t = length(in.world - frame.eye);
    var geometric = in.face_normal;
    if dot(geometric, dir) > 0.0 {
        geometric = -geometric;
    }
    var n = in.normal;
    if !(dot(n, n) > 0.0) {
        n = geometric;
    }
    if dot(n, geometric) < 0.0 {
        n = -n;
    }
    var out: GBuffer;
    out.normal_t = vec4<f32>(normalize(n), t);
    out.object = in.object + 1u;
    out.depth = 1.0 / (1.0 + t);
    return out;
}
