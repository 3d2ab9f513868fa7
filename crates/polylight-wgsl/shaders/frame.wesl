// polylight::frame: the local shading frame (polylight::ShadingFrame) in f32. Pure functions.

// glam's DVec3::any_orthonormal_vector (Duff et al., "Building an Orthonormal Basis,
// Revisited", JCGT 6(1), 2017): the tangent at exactly normal incidence.
fn any_orthonormal(n: vec3<f32>) -> vec3<f32> {
    let s = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (s + n.z);
    return vec3<f32>(n.x * n.y * a, s + n.y * n.y * a, -n.y);
}
