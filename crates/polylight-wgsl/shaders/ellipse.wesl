// Ellipse, disk and sphere lights: polylight::shape::{ellipse, sphere} in f32 (pure functions,
// no bindings). The LTC ellipse method of Heitz and Hill, "Real-Time Line- and Disk-Light
// Shading with Linearly Transformed Cosines" (SIGGRAPH 2017 course, "disk lights"): M^-1 maps
// the ellipse to an ellipse, whose cone has a closed-form vector form factor; the horizon is the
// sphere with the same vector form factor (horizon.wgsl).

import package::horizon::{clipped_cap_form_factor, sphere_form_factor};

// -eps, the negative eigenvalue of the cone: the root of the secular equation
// s(eps) = eps (1 + a x0^2 / (a + eps) + b y0^2 / (b + eps)) = 1 in [1 / (1 + x0^2 + y0^2), 1]
// (polylight::shape::ellipse::negative_eigenvalue). s is increasing and concave, so Newton from
// the left never overshoots; steps leaving the bracket bisect. f32 converges in a few steps;
// 24 bounds the loop.
fn ellipse_negative_eigenvalue(a: f32, b: f32, x0: f32, y0: f32) -> f32 {
    let ka = a * x0 * x0;
    let kb = b * y0 * y0;
    var lo = 1.0 / (1.0 + x0 * x0 + y0 * y0);
    var hi = 1.0;
    var eps = clamp(1.0 / (1.0 + ka / (a + lo) + kb / (b + lo)), lo, hi);
    for (var k = 0u; k < 24u; k++) {
        let ra = a / (a + eps);
        let rb = b / (b + eps);
        let f = eps * (1.0 + x0 * x0 * ra + y0 * y0 * rb) - 1.0;
        if f == 0.0 {
            break;
        }
        if f < 0.0 {
            lo = eps;
        } else {
            hi = eps;
        }
        let slope = 1.0 + x0 * x0 * ra * ra + y0 * y0 * rb * rb;
        var next = eps - f / slope;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        let done = abs(next - eps) <= 1e-7 * eps;
        eps = next;
        if done {
            break;
        }
    }
    return eps;
}

// The vector form factor of the cone from the origin over the ellipse c + cos t u + sin t v
// (polylight::shape::ellipse::cone_form_factor; Heitz and Hill 2017, "disk lights"): principal
// semi-axes by one Jacobi rotation of the Gram matrix of (u, v); in the frame (v1, v2, v3), v3
// the plane's normal away from the origin at distance l, the cone w^T Q w <= 0 with
// a = (l / E1)^2, b = (l / E2)^2 has form factor eps / sqrt((a + eps)(b + eps) s'(eps)) along
// its axis v1 a x0 / (a + eps) + v2 b y0 / (b + eps) + v3. vec3(0) when degenerate.
fn ellipse_cone_form_factor(c: vec3<f32>, u: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    let d11 = dot(u, u);
    let d22 = dot(v, v);
    let d12 = dot(u, v);
    // The rotation by phi, tan 2 phi = 2 d12 / (d11 - d22), from t = tan phi, the root of
    // t^2 + 2 k t - 1 = 0 (k = (d11 - d22) / (2 d12)) of magnitude <= 1, without trigonometry
    // (Golub and Van Loan, "Matrix Computations", 4th ed., sec. 8.5.2, the symmetric Schur
    // decomposition): the core takes 0.5 atan2, which picks the other root when d11 < d22 (the
    // semi-axes then swap, and the result is symmetric in them); an intrinsic's angle error
    // here would tilt the minor axis of a thin transformed ellipse by that error times E1 / E2.
    var t = 0.0;
    if d12 != 0.0 {
        let k = (d11 - d22) / (2.0 * d12);
        t = select(-1.0, 1.0, k >= 0.0) / (abs(k) + sqrt(1.0 + k * k));
    }
    let cs = inverseSqrt(1.0 + t * t);
    let sn = t * cs;
    let w1 = u * cs + v * sn;
    let w2 = v * cs - u * sn;
    let e1 = length(w1);
    let e2 = length(w2);
    if !(e1 > 0.0 && e2 > 0.0) {
        return vec3<f32>(0.0);
    }
    let v1 = w1 / e1;
    let v2 = w2 / e2;
    var v3 = cross(v1, v2);
    var l = dot(c, v3);
    if l < 0.0 {
        v3 = -v3;
        l = -l;
    }
    if !(l > 0.0) {
        return vec3<f32>(0.0);
    }
    let x0 = dot(c, v1) / l;
    let y0 = dot(c, v2) / l;
    let a = (l / e1) * (l / e1);
    let b = (l / e2) * (l / e2);
    let eps = ellipse_negative_eigenvalue(a, b, x0, y0);
    let ax = a * x0 / (a + eps);
    let by = b * y0 / (b + eps);
    let slope = 1.0 + ax * ax + by * by;
    let form_factor = eps / sqrt((a + eps) * (b + eps) * slope);
    let f = normalize(v1 * ax + v2 * by + v3) * form_factor;
    return select(vec3<f32>(0.0), f, abs(f.x) < 3.4e38 && abs(f.y) < 3.4e38 && abs(f.z) < 3.4e38);
}

// polylight::shape::Ellipse::transformed_vector_form_factor: the unclipped vector form factor of
// the ellipse's image under m_inv (centre and semi-axes relative to the shading point, local
// frame); vec3(0) for a one-sided ellipse seen from behind or its plane through the point.
// Everything is invariant to a common scale: brought near 1 first (f32 range).
fn ellipse_vector_form_factor(center: vec3<f32>, u: vec3<f32>, v: vec3<f32>, two_sided: bool, m_inv: mat3x3<f32>) -> vec3<f32> {
    let side = -dot(center, cross(u, v));
    if side == 0.0 || !(two_sided || side > 0.0) {
        return vec3<f32>(0.0);
    }
    let ac = abs(center);
    let au = abs(u);
    let av = abs(v);
    let scale = max(max(max(ac.x, max(ac.y, ac.z)), max(au.x, max(au.y, au.z))), max(av.x, max(av.y, av.z)));
    let inv = 1.0 / scale;
    return ellipse_cone_form_factor(m_inv * (center * inv), m_inv * (u * inv), m_inv * (v * inv));
}

// polylight::shape::Ellipse::integrate: 0 when the ellipse lies wholly below the true horizon,
// else the sphere approximation of its transformed vector form factor (Heitz and Hill 2017).
fn ellipse_integrate(center: vec3<f32>, u: vec3<f32>, v: vec3<f32>, two_sided: bool, m_inv: mat3x3<f32>) -> f32 {
    let top = center.z + length(vec2<f32>(u.z, v.z));
    if !(top > 0.0) {
        return 0.0;
    }
    return sphere_form_factor(ellipse_vector_form_factor(center, u, v, two_sided, m_inv));
}

// glam's any_orthonormal_vector (Duff et al., "Building an Orthonormal Basis, Revisited", JCGT
// 6(1), 2017), as polylight::shape::Ellipse::disk picks a disk's first semi-axis.
fn disk_tangent(n: vec3<f32>) -> vec3<f32> {
    let s = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (s + n.z);
    return vec3<f32>(n.x * n.y * a, s + n.y * n.y * a, -n.y);
}

// A one-sided disk of `radius` about `center` emitting toward the unit `normal`
// (polylight::shape::Ellipse::disk): an ellipse with semi-axes u, normal x u.
fn disk_integrate(center: vec3<f32>, normal: vec3<f32>, radius: f32, m_inv: mat3x3<f32>) -> f32 {
    let u = disk_tangent(normal);
    return ellipse_integrate(center, u * radius, cross(normal, u) * radius, false, m_inv);
}

// polylight::shape::Sphere::integrate (Heitz and Hill 2017): from distance d > r the sphere
// covers exactly the cone of its tangent circle, sin sigma = r / d, shaded as that disk, scaled
// by 1 / (d cos sigma): centre cos sigma along the centre's direction, radius sin sigma, facing
// the point. Inside or touching: 1 (every direction of the hemisphere sees the surface).
fn sphere_integrate(center: vec3<f32>, radius: f32, m_inv: mat3x3<f32>) -> f32 {
    let d = length(center);
    if !(d > radius) {
        return 1.0;
    }
    let sin_sigma = radius / d;
    // (d - r)(d + r) avoids the cancellation of d^2 - r^2 near the surface.
    let cos_sigma = sqrt((d - radius) * (d + radius)) / d;
    let axis = center / d;
    return disk_integrate(axis * cos_sigma, -axis, sin_sigma, m_inv);
}

// sphere_integrate for M = I (the diffuse term): the facing disk's cone is the sphere's own
// circular cone, whose vector form factor is sin^2 sigma along its axis (the ellipse method's
// circular case, exact), so the clipped cap directly, without the root find. A function of its
// own, not a branch: on llvmpipe a branch in the light loop costs both of its sides.
fn sphere_diffuse(center: vec3<f32>, radius: f32) -> f32 {
    let d = length(center);
    if !(d > radius) {
        return 1.0;
    }
    let sin_sigma = radius / d;
    return clipped_cap_form_factor(center.z / d, sin_sigma * sin_sigma);
}
