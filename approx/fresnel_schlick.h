// Schlick's Fresnel approximation as the lecture's shader has it (CONVENTIONS.md section 3):
// F = f + (1 - f)(1 - cos)^p with f = ((1 - eta) / (1 + eta))^2, eta = n1 / n2, p = 5 by
// default (the lecture used 10). Leaving the denser medium, cos is that of the transmitted
// angle, and F = 1 under total internal reflection.
#pragma once

#include <cmath>

#include "renderer/fresnel.h"

namespace iblab {

inline float fresnel_schlick(float cos_i, float eta, float power = 5) {
    float f = (1 - eta) / (1 + eta);
    f *= f;
    float c = cos_i;
    if (eta > 1) {  // from the denser medium out: the transmitted angle
        std::optional<float> cos_t = cos_transmitted(cos_i, eta);
        if (!cos_t) return 1;
        c = *cos_t;
    }
    return f + (1 - f) * std::pow(1 - c, power);
}

}  // namespace iblab
