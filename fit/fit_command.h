// `iblab fit fresnel`: the Ceres fit of Schlick's eta and power to the exact Fresnel of one IOR,
// under an explicit measure over the angles, with its .json and its plot.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "fit/fresnel_fit.h"

namespace iblab {

struct fit_fresnel_command_options {
    fresnel_fit_options fit;          // ior, inside, samples; the measure comes from `weight`
    std::string weight = "cos";       // cos (uniform in cos), angle (uniform in angle), scene:CARD
    int bins = 64;                    // of the scene's histogram over cos
    std::string output = "fit.json";  // the plot goes beside it, with .png
};

/// Parses --weight: "cos", "angle" or "scene:CARD" (the card's path into `card`). Throws
/// iblab::error naming the option and the bad value.
angle_measure parse_weight(const std::string& weight, std::string& card);

struct fit_fresnel_result {
    fit_fresnel_command_options options;
    fresnel_fit_options fit;  // as used: the measure and, for a scene, its histogram
    std::string card;         // --weight scene:CARD
    nlohmann::json measure;   // what the measure is, and for a scene where it came from
    fresnel_fit_result result;
    double seconds_fit = 0, seconds = 0;
};

/// The fit, reading the scene of --weight scene:CARD if given; writes nothing. Throws iblab::error.
fit_fresnel_result run_fit_fresnel(const fit_fresnel_command_options& options);

/// The report: top-level eta, power, ior, inside, measure, before / after RMS and max, formal_sigma
/// (null, with a note, where the covariance is rank-deficient), ceres_summary, seconds, version.
nlohmann::json to_json(const fit_fresnel_result& result);

/// The line printed after a fit: eta, power, sigma (or "sigma unavailable"), RMS and max.
std::string fit_fresnel_summary(const fresnel_fit_result& r);

/// run_fit_fresnel, then writes `output` and the plot beside it all or nothing, and prints one line.
/// Throws iblab::error.
void fit_fresnel_command(const fit_fresnel_command_options& options);

}  // namespace iblab
