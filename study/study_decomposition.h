// The error taken apart, per material, in the units of the total (relMSE against the reference,
// noise removed): each part is the relMSE between the image with one step of the approximation and
// the image without it (divided by the reference's R^2 + 0.01 like the total), and what the parts
// do not explain is its own row. Parts do not add exactly in general (errors of opposite sign
// cancel, the cross terms are left out): the rest says how far they are from adding up.
#pragma once

#include <string>
#include <vector>

#include "study/study_variants.h"

namespace iblab {

struct decomposition_part {
    std::string name, description;
    double value = 0;
    double standard_error = 0;  // of value, from the noise of the noisy images (0: noiseless)
};

struct decomposition_row {
    std::string material, type, variant;  // variant: whose total error is taken apart
    double total = 0, unexplained = 0;
    std::vector<decomposition_part> parts;
};

/// Per material seen: Lambertian (interreflection, visibility separation, irradiance approximation,
/// per-vertex interpolation), mirror and glossy (interreflection, reflection mapping), glass
/// (interreflection, Schlick against exact Fresnel, one refraction against the true path, one eta
/// against three). The total is that of the variant evaluated per pixel with the lowest relMSE
/// on the material.
std::vector<decomposition_row> decompose(const scene& s, const bvh& accel, const study_reference& reference,
                                         const std::vector<material_coverage>& seen,
                                         const std::vector<variant_result>& variants,
                                         const std::optional<fresnel_fit_summary>& fit,
                                         precompute_store& store);

}  // namespace iblab
