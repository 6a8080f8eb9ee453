// Least-squares fits (Ceres) of Schlick's approximation F = f(eta) + (1 - f(eta))(1 - cos)^p,
// over eta and p, to the exact unpolarized Fresnel reflectance of one IOR, under an explicit
// measure over the angles (the fitted values depend on it).
#pragma once

#include <string>
#include <vector>

#include "core/enum_names.h"

namespace iblab {

/// The measure over incident angles that the squared error is integrated with.
enum class angle_measure {
    uniform_cos,    // uniform in cos(theta) on [0, 1] (the default)
    uniform_angle,  // uniform in theta on [0, pi/2]
    histogram,      // a histogram over cos(theta) given by the caller (e.g. of a scene's glass pixels)
};
inline constexpr std::array angle_measure_names = {"uniform_cos", "uniform_angle", "histogram"};
template <>
inline constexpr auto& enum_names<angle_measure> = angle_measure_names;

/// One residual: Schlick at `cos_i` (the incident cosine on the side of the light's travel)
/// against `target`, with weight `weight` (the measure's quadrature weight).
struct fresnel_sample {
    double cos_i = 1, target = 0, weight = 1;
};

struct fresnel_fit_options {
    double ior = 1.5;     // > 1, the glass's; the other side is vacuum (n = 1)
    bool inside = false;  // from the glass out: eta = ior / 1, transmitted angle, F = 1 under TIR
    angle_measure measure = angle_measure::uniform_cos;
    std::vector<double> cos_histogram;  // measure = histogram: weights of equal bins over cos in [0, 1]
    // quadrature points over the measure: midpoints, or inside, split at the critical angle with
    // points crowded on both sides of it (see exact_fresnel_samples)
    int samples = 1024;
    // starting point and bounds of the fitted parameters (eta is n1 / n2, as the approximation uses).
    // The eta bounds are further kept to the side of 1 the direction needs (outside-in eta <= 1,
    // inside eta >= 1): Schlick's f is the same for eta and 1 / eta, and eta > 1 switches
    // fresnel_schlick to the transmitted angle, so the other side is another formula.
    double eta0 = 0, power0 = 5;  // eta0 = 0: start from the IOR's own eta
    // inside: Schlick's eta whose critical angle the quadrature is split at too (0: none); set by
    // fit_fresnel from one fit to the next
    double schlick_eta = 0;
    double eta_min = 0.2, eta_max = 5, power_min = 0.5, power_max = 20;
};

struct fresnel_fit_result {
    double eta = 0, power = 0;
    // Formal standard deviations from (J^T J)^-1 at the fit, scaled by the residual variance
    // 2 cost / (N - 2). The residuals are model error, not noise: these say how well the
    // quadrature pins the minimum, shrink as 1 / sqrt(samples), and are no uncertainty of the answer.
    // Only where covariance_ok: a rank-deficient Jacobian (e.g. every sample under total internal
    // reflection, where no parameter moves a residual) has no covariance, and then no sigma.
    double sigma_eta = 0, sigma_power = 0, correlation = 0;
    bool covariance_ok = false;
    double rms_before = 0, max_before = 0;  // Schlick with the IOR's eta and power 5, under the measure
    double rms_after = 0, max_after = 0;
    double eta_start = 0, power_start = 0;
    double eta_lower = 0, eta_upper = 0;  // the bounds used (after keeping eta to its side of 1)
    std::string summary;                  // Ceres' BriefReport
    bool converged = false;               // Ceres' termination type is CONVERGENCE
    std::vector<fresnel_sample> samples;
};

/// The quadrature points of the options' measure, with the exact Fresnel as the target
/// (inside: eta = ior, and F = 1 past the critical angle). Outside: the midpoint rule. Inside: the
/// measure's variable split at the critical angles of ior and of schlick_eta, each piece mapped by
/// a smoothstep with u at midpoints, which resolves the square-root kinks there. Zero-weight
/// points are left out; the weights sum to 1. Throws iblab::error on bad options.
std::vector<fresnel_sample> exact_fresnel_samples(const fresnel_fit_options& options);

/// Fits eta and power to the given samples (exact Fresnel or anything else, e.g. synthetic Schlick).
/// RMS is sqrt(sum w r^2 / sum w) and max is max |r| over the samples.
fresnel_fit_result fit_schlick(const std::vector<fresnel_sample>& samples,
                               const fresnel_fit_options& options);

/// exact_fresnel_samples, then fit_schlick; inside, refitted with the quadrature split at the
/// fitted Schlick's critical angle too until eta moves less than 1e-9 (at most 4 more fits).
fresnel_fit_result fit_fresnel(const fresnel_fit_options& options);

}  // namespace iblab
