// The error taken apart, per material, as a chain of images from the variant to the reference,
// each step removing one approximation (the variant's AO for the exact AO, its E for the exact E,
// ..., the direct render for the path render): the steps' signed per-pixel differences add up
// exactly to the variant's own difference from the reference. Each step is given as its signed
// mean (of d / sqrt(R^2 + 0.01), which adds along the chain) and its relMSE against the reference
// (noise removed), in the units of the total; relMSEs do not add (the cross terms between steps,
// negative where steps cancel), and what they leave is its own row.
#pragma once

#include <string>
#include <vector>

#include "study/study_variants.h"

namespace iblab {

struct decomposition_part {
    std::string name, description;
    double value = 0;           // relMSE of the step, noise removed
    double standard_error = 0;  // of value, from the noise of the noisy images (0: noiseless)
    double signed_mean = 0;     // of the step's d / sqrt(R^2 + 0.01); the steps' add up to signed_total
};

struct decomposition_row {
    std::string material, type, variant;    // variant: whose total error is taken apart
    double total = 0, unexplained = 0;      // relMSE; total - the parts' relMSEs (the cross terms)
    std::vector<decomposition_part> parts;  // the chain's steps, in order from the variant
    double signed_total = 0;                // the variant's own signed mean against the reference
    std::string cancellation;               // where parts pull against each other, in words (or empty)
};

/// Per material seen, the chain: Lambertian (the variant's AO, the irradiance approximation, the
/// visibility separation, punctual lights, interreflection), mirror and glossy (reflection
/// mapping, interreflection), glass (one eta against three where the variant has one, Schlick
/// against exact Fresnel, one refraction against the true path, interreflection). The total is that of the
/// variant evaluated per pixel with the lowest relMSE on the material.
std::vector<decomposition_row> decompose(const scene& s, const bvh& accel, const study_reference& reference,
                                         const std::vector<material_coverage>& seen,
                                         const std::vector<variant_result>& variants,
                                         const std::optional<fresnel_fit_summary>& fit,
                                         precompute_store& store);

}  // namespace iblab
