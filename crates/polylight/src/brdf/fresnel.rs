//! Schlick's Fresnel approximation, split the way the LTC tables store it.

/// The Schlick weight `(1 - cos)^5`, clamped to `cos` in `[0, 1]`.
///
/// Schlick, "An Inexpensive BRDF Model for Physically-based Rendering", 1994, eq. 15.
#[must_use]
pub fn schlick_weight(cos_theta: f64) -> f64 {
    let m = (1.0 - cos_theta).clamp(0.0, 1.0);
    let m2 = m * m;
    m2 * m2 * m
}

/// Schlick Fresnel `F = f0 + (1 - f0) (1 - cos)^5`.
///
/// Because it is affine in `f0`, the specular integral splits into two table terms:
/// `∫ f cos F = f0 ∫ f cos + (1 - f0) ∫ f cos (1 - V·H)^5 = f0 norm + (1 - f0) fresnel`.
#[must_use]
pub fn fresnel_schlick(f0: f64, cos_theta: f64) -> f64 {
    f0 + (1.0 - f0) * schlick_weight(cos_theta)
}
