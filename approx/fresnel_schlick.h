// Schlick's Fresnel approximation as the lecture's shader has it (CONVENTIONS.md section 3):
// F = f + (1 - f)(1 - cos)^p with f = ((1 - eta) / (1 + eta))^2, eta = n1 / n2, p = 5 by
// default (the lecture used 10). Leaving the denser medium, cos is that of the transmitted
// angle, and F = 1 under total internal reflection. A template over eta's scalar type, so that
// fit/'s Fresnel fit differentiates this very formula (Ceres' Jet); cos_i and power convert to it.
#pragma once

#include <cmath>
#include <type_traits>

#include "renderer/fresnel.h"

namespace iblab {

template <typename T>
T fresnel_schlick(std::type_identity_t<T> cos_i, T eta, std::type_identity_t<T> power = T(5)) {
    using std::pow;
    T f = (T(1) - eta) / (T(1) + eta);
    f *= f;
    T c = cos_i;
    if (eta > T(1)) {  // from the denser medium out: the transmitted angle
        std::optional<T> cos_t = cos_transmitted(cos_i, eta);
        if (!cos_t) return T(1);
        c = *cos_t;
    }
    return f + (T(1) - f) * pow(T(1) - c, power);
}

}  // namespace iblab
