// `iblab irradiance`: an irradiance environment map of a lat-long, cube or angular map, by the
// 9-term spherical harmonics or by brute-force convolution, with its .json.
#pragma once

#include <string>

#include "approx/sh9.h"

namespace iblab {

enum class irradiance_method { sh9, convolve };

struct irradiance_options {
    std::string input;
    std::string format = "auto";
    irradiance_method method = irradiance_method::sh9;
    sh_window window = sh_window::none;
    int width = 128, height = 64;  // of the lat-long output
    std::string output = "irradiance.exr";
};

/// Writes `output` (E in R, G, B, a lat-long map) and `output + ".json"` (method, window, the
/// "sh9" coefficients as nine [r, g, b] triples and their basis, the minimum and the negative
/// fraction of the map, times in seconds). Throws iblab::error.
void irradiance_command(const irradiance_options& options);

}  // namespace iblab
