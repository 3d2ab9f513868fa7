// Analytic ray hits in an object's local space, as polylight_render::intersect does in f64:
// the unit plane square, the cube and the sphere. Part of the shading module (the shading pass
// casts each pixel's ray against every analytic object itself).

import package::common::{frame, objects};

// polylight_render::intersect::T_MIN.
const T_MIN: f32 = 1e-9;
const F32_MAX: f32 = 3.4028235e38;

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

// The nearest hit so far: world normal (not normalised), ray distance t, position in the
// object buffer + 1 (0: nothing hit) and the object's scene index (ties go to the lower one,
// as in the CPU's scan of the scene's objects).
struct Hit {
    normal: vec3<f32>,
    t: f32,
    id: u32,
    index: u32,
}

// `best`, or the hit `hit` (local normal, t; t < 0 for a miss) of object `k` if it is nearer.
// `two_sided`: the normal turns to face the ray (the plane square, intersect.rs).
fn nearer(best: Hit, k: u32, hit: vec4<f32>, dir: vec3<f32>, two_sided: bool) -> Hit {
    let index = objects[k].index;
    var n = objects[k].normal_to_world * hit.xyz;
    n = select(n, -n, two_sided && dot(n, dir) > 0.0);
    let closer = hit.w >= 0.0 && (hit.w < best.t || (hit.w == best.t && index < best.index));
    return Hit(
        select(best.normal, n, closer),
        select(best.t, hit.w, closer),
        select(best.id, k + 1u, closer),
        select(best.index, index, closer),
    );
}

// Casts the pixel's ray `dir` (unit, from the eye) against every analytic object and keeps the
// nearest hit, starting from `start` (the mesh hit of the visibility pass, if any). One loop
// per shape over its range of the object buffer, each without branches in its body, in the
// do-while form, and skipped when empty: on llvmpipe a branch inside a loop costs both of its
// sides and a loop's exit test at the top costs one more pass through the body, while a
// branch outside any loop is skipped when no lane of the block takes it.
//
// llvmpipe runs every block whatever its condition, so each shape's loop is also compiled in
// only when the frame has such objects (the SHADE_* overrides, `crate::renderer::ShadeVariant`).
override SHADE_PLANES: bool = true;
override SHADE_BOXES: bool = true;
override SHADE_SPHERES: bool = true;

fn cast_analytic(dir: vec3<f32>, start: Hit) -> Hit {
    var best = start;
    if SHADE_PLANES && frame.plane_end > 0u {
        var k = 0u;
        loop {
            best = nearer(best, k, hit_plane(objects[k].local_eye, objects[k].world_to_local * dir), dir, true);
            continuing {
                k++;
                break if k >= frame.plane_end;
            }
        }
    }
    if SHADE_BOXES && frame.box_end > frame.plane_end {
        var k = frame.plane_end;
        loop {
            best = nearer(best, k, hit_box(objects[k].local_eye, objects[k].world_to_local * dir), dir, false);
            continuing {
                k++;
                break if k >= frame.box_end;
            }
        }
    }
    if SHADE_SPHERES && frame.sphere_end > frame.box_end {
        var k = frame.box_end;
        loop {
            best = nearer(best, k, hit_sphere(objects[k].local_eye, objects[k].world_to_local * dir), dir, false);
            continuing {
                k++;
                break if k >= frame.sphere_end;
            }
        }
    }
    return best;
}
