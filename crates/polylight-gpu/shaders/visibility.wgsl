// Pass 1, primary visibility: rasterise each object's proxy triangles (plane square, box,
// the bounding cube of a sphere, mesh triangles), intersect the pixel's ray with the analytic
// primitive in the fragment (as polylight_render::intersect does in f64), and keep the nearest
// hit with a depth test on frag_depth = 1 / (1 + t) (compare Greater, cleared to 0).
// Output: G-buffer (world normal, t) and object index + 1 (0 = nothing hit).

// Clip-space near plane (world units). Only proxies closer than this to the eye are clipped;
// the depth itself comes from the ray distance t.
const NEAR: f32 = 1e-4;
// polylight_render::intersect::T_MIN.
const T_MIN: f32 = 1e-9;
const F32_MAX: f32 = 3.4028235e38;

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

const MISS: vec4<f32> = vec4<f32>(0.0, 0.0, 0.0, -1.0);

// The square |x|, |z| <= 1 at y = 0: t = -o.y / d.y, local normal +y (intersect.rs hit_plane).
fn hit_plane(o: vec3<f32>, d: vec3<f32>) -> vec4<f32> {
    if d.y == 0.0 {
        return MISS;
    }
    let t = -o.y / d.y;
    if !(t > T_MIN && t < F32_MAX) {
        return MISS;
    }
    let p = o + d * t;
    if abs(p.x) <= 1.0 && abs(p.z) <= 1.0 {
        return vec4<f32>(0.0, 1.0, 0.0, t);
    }
    return MISS;
}

// The cube [-1, 1]^3 by slabs (intersect.rs hit_box): enter at the largest entry, leave at the
// smallest exit; from inside, the exit is the hit. An axis with d = 0 constrains nothing when
// the origin is inside its slab (the f64 code drops the NaN of 0 * inf the same way).
fn hit_box(o: vec3<f32>, d: vec3<f32>) -> vec4<f32> {
    var t_near = -F32_MAX;
    var t_far = F32_MAX;
    for (var i = 0; i < 3; i++) {
        if d[i] == 0.0 {
            if abs(o[i]) > 1.0 {
                return MISS;
            }
        } else {
            let a = (-1.0 - o[i]) / d[i];
            let b = (1.0 - o[i]) / d[i];
            t_near = max(t_near, min(a, b));
            t_far = min(t_far, max(a, b));
        }
    }
    if t_near > t_far || t_far <= T_MIN {
        return MISS;
    }
    let t = select(t_far, t_near, t_near > T_MIN);
    let p = o + d * t;
    let q = abs(p);
    var n: vec3<f32>;
    if q.x >= q.y && q.x >= q.z {
        n = vec3<f32>(sign_nonzero(p.x), 0.0, 0.0);
    } else if q.y >= q.z {
        n = vec3<f32>(0.0, sign_nonzero(p.y), 0.0);
    } else {
        n = vec3<f32>(0.0, 0.0, sign_nonzero(p.z));
    }
    return vec4<f32>(n, t);
}

// f64::signum for non-zero values (the box normal's sign).
fn sign_nonzero(x: f32) -> f32 {
    return select(-1.0, 1.0, x >= 0.0);
}

// The unit sphere (intersect.rs hit_sphere), in the cancellation-free form of Haines et al.,
// "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems (2019), ch. 7:
// with t* = -o.d / d.d the closest approach and l = o + t* d, the roots are
// t = t* -+ sqrt((1 - l.l) / d.d), instead of b^2 - a c, which cancels in f32.
fn hit_sphere(o: vec3<f32>, d: vec3<f32>) -> vec4<f32> {
    let a = dot(d, d);
    let t_mid = -dot(o, d) / a;
    let l = o + d * t_mid;
    let disc = 1.0 - dot(l, l);
    if !(disc >= 0.0) {
        return MISS;
    }
    let h = sqrt(disc / a);
    var t = t_mid - h;
    if !(t > T_MIN) {
        t = t_mid + h;
        if !(t > T_MIN) {
            return MISS;
        }
    }
    return vec4<f32>(o + d * t, t);
}

@fragment
fn fs_main(in: VertexOut) -> GBuffer {
    let object = objects[in.object];
    let dir = camera_ray(in.clip.xy);
    var t: f32;
    var n: vec3<f32>;
    if object.shape == SHAPE_MESH {
        // Triangles: the rasterised point and the interpolated normal. Meshes are two-sided
        // (intersect.rs mesh_bvh): the geometric normal turns to face the ray and the shading
        // normal to its side.
        t = length(in.world - frame.eye);
        var geometric = in.face_normal;
        if dot(geometric, dir) > 0.0 {
            geometric = -geometric;
        }
        n = in.normal;
        if !(dot(n, n) > 0.0) {
            n = geometric;
        }
        if dot(n, geometric) < 0.0 {
            n = -n;
        }
    } else {
        let d = object.world_to_local * dir;
        var hit: vec4<f32>;
        if object.shape == SHAPE_PLANE {
            hit = hit_plane(object.local_eye, d);
        } else if object.shape == SHAPE_BOX {
            hit = hit_box(object.local_eye, d);
        } else {
            hit = hit_sphere(object.local_eye, d);
        }
        if hit.w < 0.0 {
            discard;
        }
        t = hit.w;
        n = object.normal_to_world * hit.xyz;
        // The plane square is two-sided: its normal faces the ray (intersect.rs).
        if object.shape == SHAPE_PLANE && dot(n, dir) > 0.0 {
            n = -n;
        }
    }
    var out: GBuffer;
    out.normal_t = vec4<f32>(normalize(n), t);
    out.object = in.object + 1u;
    out.depth = 1.0 / (1.0 + t);
    return out;
}
