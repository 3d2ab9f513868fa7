// polylight::table_lookup: the LTC table as a filtered texture (polylight::LtcTable::lookup's
// uv mapping) and the table's inverse matrix. Pure functions: the caller passes its own
// texture and sampler (polylight_wgsl::table::create_table_texture makes both; layer 0 holds
// M^-1 (x, y, z, w), layer 1 (norm, fresnel, 0, 0); linear filtering, clamp to edge).

struct LtcEntry {
    m_inv: vec4<f32>,
    norm: f32,
    fresnel: f32,
}


// LtcTable::lookup: uv = (roughness, sqrt(1 - cos theta)) (N - 1) / N + 1/(2N), inputs
// clamped to [0, 1], filtered by the sampler at texel centres (Heitz et al. 2016, section 4:
// the table over roughness and view elevation). `roughness` is perceptual (alpha = roughness^2).
fn ltc_lookup(ltc_table: texture_2d_array<f32>, ltc_sampler: sampler, roughness: f32, cos_theta: f32) -> LtcEntry {
    let n = f32(textureDimensions(ltc_table).x);
    let scale = (n - 1.0) / n;
    let bias = 0.5 / n;
    let u = clamp(roughness, 0.0, 1.0) * scale + bias;
    let v = sqrt(clamp(1.0 - clamp(cos_theta, 0.0, 1.0), 0.0, 1.0)) * scale + bias;
    let m = textureSampleLevel(ltc_table, ltc_sampler, vec2<f32>(u, v), 0, 0.0);
    let a = textureSampleLevel(ltc_table, ltc_sampler, vec2<f32>(u, v), 1, 0.0);
    return LtcEntry(m, a.x, a.y);
}

// M^-1 = [[x, 0, z], [0, 1, 0], [y, 0, w]] (rows) applied to p (polylight::TableEntry).
fn apply_m_inv(m: vec4<f32>, p: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(m.x * p.x + m.z * p.z, p.y, m.y * p.x + m.w * p.z);
}

// The same M^-1 as a matrix, for the shape lights' integrals (columns (x, 0, y), (0, 1, 0), (z, 0, w)).
fn ltc_matrix(m: vec4<f32>) -> mat3x3<f32> {
    return mat3x3<f32>(vec3<f32>(m.x, 0.0, m.y), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(m.z, 0.0, m.w));
}
