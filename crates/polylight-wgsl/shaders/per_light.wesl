// Per-light specular: polylight::per_light (PerLightLobe::integrate and LightTerms::specular) in
// f32. The table gives every light the lobe's averages: the Schlick weight fresnel / norm, and
// norm * D_ltc for the lobe's shape. Here both are taken at the light's direction L = M F
// (F the clipped image's vector form factor, PolygonIntegrals.specular), each blended toward
// the table's average by the share s = I / h of the LTC's mass above the horizon the light
// holds: the Schlick weight as s w_lobe + (1 - s) w(L), the shape as t + (1 - t) f cos(L) /
// (norm D_ltc(L)) with t = s^(1/3), capped so that no light reflects more than the lobe's
// albedo. The core's docs give the measurements behind the blends.
//
// Compiled in by the pipeline overrides below (renderer::ShadeVariant, from the renderer's
// polylight::SpecularMode); with both false light_specular is the table's
// `specular_albedo * I`, the same bits as before this file existed.

import package::float::not_finite;
import package::table::{LtcEntry, apply_m_inv};
override SHADE_PER_LIGHT_FRESNEL: bool = false;
override SHADE_PER_LIGHT_LOBE: bool = false;

const PER_LIGHT_PI: f32 = 3.14159265358979;

// One view and material's lobe, set up once per pixel (PerLightLobe::new).
struct PerLightLobe {
    // M^-1 (apply_m_inv's layout) and M, its inverse (zero for a singular M^-1).
    m_inv: vec4<f32>,
    m: mat3x3<f32>,
    // |det M^-1|: the LTC density's scale.
    det_m_inv: f32,
    // GGX alpha^2.
    alpha2: f32,
    // Unit local view (xz-plane).
    view: vec3<f32>,
    // The table's norm and fresnel / norm (the lobe's average Schlick weight).
    norm: f32,
    lobe_weight: f32,
    // The LTC's mass above the horizon (polylight::ltc::horizon_mass): a whole lobe's integral.
    horizon_mass: f32,
}

// M^-1 = [[x, 0, z], [0, 1, 0], [y, 0, w]] has det = x w - y z, M = [[w, 0, -z], [0, det, 0],
// [-y, 0, x]] / det, and M's third row n = (-y, 0, x) / det gives the horizon's mass
// (1 + n.z / |n|) / 2 = (1 + sign(det) x / sqrt(x^2 + y^2)) / 2.
fn per_light_lobe(entry: LtcEntry, alpha2: f32, view: vec3<f32>) -> PerLightLobe {
    let q = entry.m_inv;
    let det = q.x * q.w - q.y * q.z;
    // Normal, finite, not subnormal: otherwise no direction maps back and every light gets the
    // table's averages (share 1), never NaN.
    let invertible = abs(det) >= 1.17549435e-38 && abs(det) < 3.4e38;
    let d = select(0.0, 1.0 / det, invertible);
    let m = mat3x3<f32>(vec3<f32>(q.w * d, 0.0, -q.y * d), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(-q.z * d, 0.0, q.x * d));
    let mass = 0.5 * (1.0 + sign(det) * q.x * inverseSqrt(max(q.x * q.x + q.y * q.y, 1e-30)));
    let norm = entry.norm;
    let lobe_weight = select(0.0, clamp(entry.fresnel / norm, 0.0, 1.0), norm > 0.0);
    return PerLightLobe(q, m, select(0.0, abs(det), invertible), alpha2, view, norm, lobe_weight, select(0.0, mass, invertible));
}

// GGX D(h) G2(v, l) / (4 v.z), Fresnel 1 (polylight::brdf::Ggx::eval_cos, with D's
// denominator as h.xy^2 + h.z^2 alpha^2, free of cancellation at the peak).
fn per_light_ggx_cos(alpha2: f32, v: vec3<f32>, l: vec3<f32>) -> f32 {
    let h_sum = v + l;
    let len2 = dot(h_sum, h_sum);
    if !(v.z > 0.0 && l.z > 0.0 && len2 > 0.0) {
        return 0.0;
    }
    let h = h_sum * inverseSqrt(len2);
    let t = dot(h.xy, h.xy) + h.z * h.z * alpha2;
    let d = alpha2 / (PER_LIGHT_PI * t * t);
    let xv = alpha2 * dot(v.xy, v.xy) / (v.z * v.z);
    let xl = alpha2 * dot(l.xy, l.xy) / (l.z * l.z);
    let lambda_v = xv / (2.0 * (sqrt(1.0 + xv) + 1.0));
    let lambda_l = xl / (2.0 * (sqrt(1.0 + xl) + 1.0));
    return d / ((1.0 + lambda_v + lambda_l) * 4.0 * v.z);
}

// The LTC's density at unit w (Heitz et al. 2016, eq. 1): (M^-1 w).z / pi |det M^-1| / |M^-1 w|^4.
fn per_light_ltc_density(lobe: PerLightLobe, w: vec3<f32>) -> f32 {
    let wo = apply_m_inv(lobe.m_inv, w);
    let len2 = dot(wo, wo);
    return select(0.0, wo.z / PER_LIGHT_PI * lobe.det_m_inv / (len2 * len2), wo.z > 0.0 && len2 > 0.0);
}

// A light's specular colour from its clipped vector form factor f (f.z = I >= 0), for Schlick
// f0; `specular_albedo` = f0 norm + (1 - f0) fresnel is the table's (shade).
fn light_specular(lobe: PerLightLobe, f: vec3<f32>, f0: vec3<f32>, specular_albedo: vec3<f32>) -> vec3<f32> {
    let integral = f.z;
    if !(SHADE_PER_LIGHT_FRESNEL || SHADE_PER_LIGHT_LOBE) {
        return specular_albedo * integral;
    }
    if !(integral > 0.0) {
        return vec3<f32>(0.0);
    }
    let mf = lobe.m * f;
    let towards_light = select(vec3<f32>(0.0), mf * inverseSqrt(dot(mf, mf)), dot(mf, mf) > 0.0);
    let share = select(1.0, min(integral / lobe.horizon_mass, 1.0), lobe.horizon_mass > 0.0);
    var weight = lobe.lobe_weight;
    if SHADE_PER_LIGHT_FRESNEL {
        let h_sum = lobe.view + towards_light;
        let half = select(vec3<f32>(0.0), h_sum * inverseSqrt(dot(h_sum, h_sum)), dot(h_sum, h_sum) > 0.0);
        let m = clamp(1.0 - dot(lobe.view, half), 0.0, 1.0);
        let m2 = m * m;
        weight = share * lobe.lobe_weight + (1.0 - share) * (m2 * m2 * m);
    }
    var ratio = 1.0;
    if SHADE_PER_LIGHT_LOBE {
        let stand_in = lobe.norm * per_light_ltc_density(lobe, towards_light);
        let point_ratio = per_light_ggx_cos(lobe.alpha2, lobe.view, towards_light) / stand_in;
        // No density there (a light only grazing the LTC's support): the table's shape stands.
        let r = select(1.0, point_ratio, stand_in > 0.0 && !not_finite(point_ratio));
        let t = select(0.0, pow(share, 1.0 / 3.0), share > 0.0);
        ratio = min(t + (1.0 - t) * r, 1.0 / integral);
    }
    return integral * lobe.norm * ratio * (f0 + (vec3<f32>(1.0) - f0) * weight);
}
