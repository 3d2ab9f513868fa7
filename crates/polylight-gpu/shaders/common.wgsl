// Shared by both passes of polylight-gpu: the frame uniform, the object table and the pinhole
// camera of polylight_render::CameraRays. Concatenated in front of visibility.wgsl and
// shade.wgsl (WGSL has no includes).

// Camera and image (group 0, binding 0 in both passes). Host twin: gpu_types::FrameUniform.
struct Frame {
    eye: vec3<f32>,
    tan_half_fov: f32,
    forward: vec3<f32>,
    width: f32,
    right: vec3<f32>,
    height: f32,
    up: vec3<f32>,
    light_count: u32,
    // Convex lights, first in the light buffer.
    convex_lights: u32,
    // The object buffer holds planes, boxes, spheres, then meshes: where each shape ends.
    plane_end: u32,
    box_end: u32,
    sphere_end: u32,
    // 1 when the visibility pass drew meshes into the G-buffer, else 0 (it is not drawn).
    mesh_pass: u32,
    // Shape lights (tubes, disks, ellipses, spheres) in their own buffer (shape_lights.wgsl).
    shape_lights: u32,
    // Polygon lights' horizon: 0 clip exactly, 1 the sphere approximation
    // (sphere_approximation.wgsl). Host twin: gpu_types::horizon_code.
    horizon: u32,
    // Shape lights are sorted by kind: tubes up to tube_end, ellipses up to ellipse_end, then
    // spheres up to shape_lights.
    tube_end: u32,
    ellipse_end: u32,
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

// One scene object (group 0, binding 1). `local_eye` is the eye in the object's local space,
// computed in f64 on the host: every primary ray starts there. Host twin: gpu_types::ObjectData.
struct Object {
    world_to_local: mat3x3<f32>,
    normal_to_world: mat3x3<f32>,
    local_eye: vec3<f32>,
    shape: u32,
    material: u32,
    // Index in the scene's object list (the buffer is ordered by shape).
    index: u32,
}

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<storage, read> objects: array<Object>;

const SHAPE_PLANE: u32 = 0u;
const SHAPE_BOX: u32 = 1u;
const SHAPE_SPHERE: u32 = 2u;
const SHAPE_MESH: u32 = 3u;

// The unit ray through the pixel centre `pixel` (framebuffer coordinates, y down, already at
// x + 1/2, y + 1/2): CameraRays::ray, `normalize(f + sx r + sy u)` with
// sx = (2 px / w - 1) tan(fov/2) w / h, sy = (1 - 2 py / h) tan(fov/2).
fn camera_ray(pixel: vec2<f32>) -> vec3<f32> {
    let sx = (2.0 * pixel.x / frame.width - 1.0) * frame.tan_half_fov * (frame.width / frame.height);
    let sy = (1.0 - 2.0 * pixel.y / frame.height) * frame.tan_half_fov;
    return normalize(frame.forward + frame.right * sx + frame.up * sy);
}
