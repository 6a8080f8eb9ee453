// Reflection, refraction and the exact unpolarized Fresnel reflectance of a smooth dielectric.
// eta = n1 / n2 (incident medium over transmitted medium), as in CONVENTIONS.md section 3.
// cos_transmitted and fresnel_dielectric are templates over the scalar so that fit/'s Fresnel fit
// can evaluate them in double and differentiate through them (Ceres' Jet); the scalar is
// eta's type, and cos_i converts to it.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <type_traits>

#include "core/math.h"

namespace iblab {

/// Mirror direction of wo about n (both pointing away from the surface).
inline vec3 reflect(vec3 wo, vec3 n) {
    return 2 * dot(wo, n) * n - wo;
}

/// Cosine of the transmitted angle by Snell's law; empty under total internal reflection.
template <typename T>
std::optional<T> cos_transmitted(std::type_identity_t<T> cos_i, T eta) {
    using std::sqrt;
    T sin2_t = eta * eta * std::max(T(0), T(1) - cos_i * cos_i);
    if (sin2_t >= T(1)) return std::nullopt;
    return sqrt(T(1) - sin2_t);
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
template <typename T>
T fresnel_dielectric(std::type_identity_t<T> cos_i, T eta) {
    // no interface: nothing reflects, also at grazing incidence (where Snell's test below would
    // take cos_i = 0 for total internal reflection)
    if (eta == T(1)) return T(0);
    std::optional<T> cos_t = cos_transmitted(cos_i, eta);
    if (!cos_t) return T(1);
    T rs = (eta * cos_i - *cos_t) / (eta * cos_i + *cos_t);
    T rp = (cos_i - eta * *cos_t) / (cos_i + eta * *cos_t);
    return (rs * rs + rp * rp) / T(2);
}

}  // namespace iblab
