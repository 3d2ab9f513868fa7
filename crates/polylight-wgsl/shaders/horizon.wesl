// Clipless horizon handling: polylight::horizon in f32 (pure functions, no bindings; used by the
// shading pass and by the shape-function test kernel).
//
// Closed form, not the SphereTable texture: it is exact (the 64x64 table's bilinear error is
// largest just where caps straddle the horizon) and needs no extra binding; its cost is two
// short atan polynomials and four square roots, only for caps that straddle the horizon.

const HORIZON_PI: f32 = 3.14159265358979;
const HORIZON_HALF_PI: f32 = 1.57079632679490;

// atan(num / den) for num, den >= 0 (not both 0), to about 2 ulps: the single-precision atan of
// Moshier's Cephes library (atanf.c: reduction by tan(pi/8) and pi/4, a degree-9 odd minimax
// polynomial). WGSL only promises its atan and acos to 4096 ulps, and llvmpipe's acos is off by
// up to 1.6e-4; the clipped-cap form below cancels terms of size ~0.3 down to results of 1e-5,
// so it needs better ones.
fn horizon_atan_ratio(num: f32, den: f32) -> f32 {
    let swap = num > den;
    let t = select(num / den, den / num, swap);
    let reduce = t > 0.41421356;
    let x = select(t, (t - 1.0) / (t + 1.0), reduce);
    let z = x * x;
    let p = (((8.05374449538e-2 * z - 1.38776856032e-1) * z + 1.99777106478e-1) * z - 3.33329491539e-1) * z * x + x;
    let angle = p + select(0.0, 0.25 * HORIZON_PI, reduce);
    return select(angle, HORIZON_HALF_PI - angle, swap);
}

// acos(y) for y in [-1, 1] as 2 atan(sqrt(1 - y) / sqrt(1 + y)) (exact differences in f32
// where they matter: 1 - y near y = 1, 1 + y near y = -1).
fn horizon_acos(y: f32) -> f32 {
    return 2.0 * horizon_atan_ratio(sqrt(max(1.0 - y, 0.0)), sqrt(max(1.0 + y, 0.0)));
}

// (1/pi) ∫_cap max(0, w.z) dw for a spherical cap of half-angle sigma (given as sin^2 sigma)
// whose centre is at cos theta from the normal: polylight::horizon::clipped_cap_form_factor,
// Snyder, "Area Light Sources for Real-Time Graphics" (MSR-TR-96-11, 1996), in the form of
// Lagarde and de Rousiers, "Moving Frostbite to PBR" (SIGGRAPH 2014 course, listing 7):
// x = sqrt(1 / sin^2 sigma - 1), y = -x cot theta,
// pi E = sin^2 sigma (cos theta acos y - x sin theta sqrt(1 - y^2)) + atan(sin theta sqrt(1 - y^2) / x)
// for a straddling cap; sin^2 sigma cos theta wholly above, 0 wholly below.
fn clipped_cap_form_factor(cos_theta_in: f32, sin2_sigma_in: f32) -> f32 {
    let cos_theta = clamp(cos_theta_in, -1.0, 1.0);
    let sin2_sigma = clamp(sin2_sigma_in, 0.0, 1.0);
    if cos_theta * cos_theta >= sin2_sigma {
        return sin2_sigma * max(cos_theta, 0.0);
    }
    // Here sin theta > sin sigma >= 0 and sigma > 0.
    let sin_theta = sqrt(1.0 - cos_theta * cos_theta);
    var energy = cos_theta * HORIZON_HALF_PI + HORIZON_HALF_PI;
    if sin2_sigma < 1.0 {
        let x = sqrt(1.0 / sin2_sigma - 1.0);
        let y = clamp(-x * cos_theta / sin_theta, -1.0, 1.0);
        let s = sin_theta * sqrt(1.0 - y * y);
        energy = (cos_theta * horizon_acos(y) - x * s) * sin2_sigma + horizon_atan_ratio(s, x);
    }
    return clamp(energy / HORIZON_PI, 0.0, 1.0);
}

// polylight::horizon::sphere_form_factor: the sphere approximation of the horizon-clipped form
// factor from an unclipped vector form factor f pointing toward the light (Heitz and Hill,
// "Real-Time Line- and Disk-Light Shading with LTCs", SIGGRAPH 2017 course): the cap with the
// same vector form factor, |f| = sin^2 sigma, centre at cos theta = f.z / |f|. 0 for f = 0.
fn sphere_form_factor(f: vec3<f32>) -> f32 {
    let len = length(f);
    if !(len > 0.0 && len < 3.4e38) {
        return 0.0;
    }
    return clipped_cap_form_factor(f.z / len, min(len, 1.0));
}

// The edge a -> a + e's vector integral theta (a x b) / |a x b| / (2 pi) (Heitz et al. 2016,
// eq. 11, one edge of the vector form factor: what the polygons' sphere approximation sums),
// from the edge vector e as shade.wgsl's edge_z_from does, with theta = atan2(|a x b|, a.b) by
// horizon_atan_ratio (2 ulps) rather than the rational theta_over_sin_fast (1.5e-6 relative):
// a small light's edge terms are O(size / distance) and cancel to a sum O((size / distance)^2),
// and the clipped-cap form divides a direction error of that sum by the cap's angular radius.
fn edge_vector_from(a: vec3<f32>, e: vec3<f32>) -> vec3<f32> {
    let b = a + e;
    if !(dot(a, a) > 0.0 && dot(b, b) > 0.0) {
        return vec3<f32>(0.0);
    }
    let l = inverseSqrt(dot(a, a)) * inverseSqrt(dot(b, b));
    let c = cross(a, e) * l;
    let cos_theta = dot(a, b) * l;
    let sin_theta = length(c);
    // theta / sin theta: 1 in the limit of equal directions (atan(s / c) / s is accurate down
    // to s = 0); for nearly opposite vertices (an edge through the point's antipode) sin^2 is
    // bounded below by 1e-7 as theta_over_sin_fast does.
    let theta = horizon_atan_ratio(sin_theta, abs(cos_theta));
    let ratio = select(
        select(theta / sin_theta, 1.0, sin_theta == 0.0),
        (HORIZON_PI - theta) / max(sin_theta, 3.1622776e-4),
        cos_theta < 0.0,
    );
    return c * (ratio / (2.0 * HORIZON_PI));
}
