// Reflection, refraction and the exact unpolarized Fresnel reflectance of a smooth dielectric.
// eta = n1 / n2 (incident medium over transmitted medium), as in CONVENTIONS.md section 3.
#pragma once

#include <optional>

#include "renderer/math.h"

namespace iblab {

/// Mirror direction of wo about n (both pointing away from the surface).
inline vec3 reflect(vec3 wo, vec3 n) {
    return 2 * dot(wo, n) * n - wo;
}

/// Cosine of the transmitted angle by Snell's law; empty under total internal reflection.
inline std::optional<float> cos_transmitted(float cos_i, float eta) {
    float sin2_t = eta * eta * std::max(0.0f, 1 - cos_i * cos_i);
    if (sin2_t >= 1) return std::nullopt;
    return std::sqrt(1 - sin2_t);
}

/// Refracted direction of wo (pointing away, on n's side) through the interface; empty under
/// total internal reflection.
inline std::optional<vec3> refract(vec3 wo, vec3 n, float eta) {
    float cos_i = dot(wo, n);
    std::optional<float> cos_t = cos_transmitted(cos_i, eta);
    if (!cos_t) return std::nullopt;
    return -eta * wo + (eta * cos_i - *cos_t) * n;
}

/// Exact unpolarized Fresnel reflectance (Rs + Rp) / 2 for the incident cosine cos_i >= 0;
/// 1 under total internal reflection.
inline float fresnel_dielectric(float cos_i, float eta) {
    std::optional<float> cos_t = cos_transmitted(cos_i, eta);
    if (!cos_t) return 1;
    float rs = (eta * cos_i - *cos_t) / (eta * cos_i + *cos_t);
    float rp = (cos_i - eta * *cos_t) / (cos_i + eta * *cos_t);
    return (rs * rs + rp * rp) / 2;
}

}  // namespace iblab
