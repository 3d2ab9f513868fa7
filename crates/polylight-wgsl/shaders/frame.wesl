// polylight::frame: the local shading frame (polylight::ShadingFrame) in f32. Pure functions.

// glam's DVec3::any_orthonormal_vector (Duff et al., "Building an Orthonormal Basis,
// Revisited", JCGT 6(1), 2017): the tangent at exactly normal incidence.
fn any_orthonormal(n: vec3<f32>) -> vec3<f32> {
    let s = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (s + n.z);
    return vec3<f32>(n.x * n.y * a, s + n.y * n.y * a, -n.y);
}

// The local shading frame of unit normal n and unit view v (polylight::ShadingFrame, the
// convention of every module: normal +z, view in the xz-plane with x >= 0):
// t1 = normalize(v - n (n.v)), or any_orthonormal(n) at normal incidence, t2 = n x t1.
// `cos_v` = n.v (the table's view; the light integrals need n.v > 0) and `sin_v` = |v - n (n.v)|
// (the local view is (sin_v, 0, cos_v)).
struct ShadingFrame {
    t1: vec3<f32>,
    t2: vec3<f32>,
    cos_v: f32,
    sin_v: f32,
}

fn shading_frame(n: vec3<f32>, v: vec3<f32>) -> ShadingFrame {
    let cos_v = dot(n, v);
    var t1 = v - n * cos_v;
    let l = length(t1);
    if l > 0.0 {
        t1 = t1 / l;
    } else {
        t1 = any_orthonormal(n);
    }
    return ShadingFrame(t1, cross(n, t1), cos_v, l);
}

// World to local: the matrix whose rows are t1, t2 and n (local = frame_to_local(..) * world).
fn frame_to_local(t1: vec3<f32>, t2: vec3<f32>, n: vec3<f32>) -> mat3x3<f32> {
    return transpose(mat3x3<f32>(t1, t2, n));
}
