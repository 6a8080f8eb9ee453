// Converting an environment map between the layouts of CONVENTIONS.md section 2 by integrating
// over the target texels, so that no light is lost (a point lookup per texel can miss a sun).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "scene/envmap.h"

namespace iblab {

/// Every source texel's flux (radiance x solid angle), spread over sub-points of it, lands in
/// the target texel each sub-point falls in; a target texel's radiance is its flux over its
/// solid angle. Sub-points are half a target texel apart where they land; a target texel that
/// still receives none takes the source at its centre. For a cube map
/// width = height = the face size. The result has the source's rotation baked in.
envmap convert_envmap(const envmap& source, env_layout to, int width, int height);

struct envconvert_options {
    std::string input, format = "auto", output;
    env_layout to = env_layout::cube;
    int width = 0, height = 0;  // 0: keep about the source's texel count
};

struct envconvert_result {
    envconvert_options options;
    env_layout from = env_layout::latlong;
    envmap converted;
    std::array<double, 3> integral_source{}, integral_result{};  // of radiance x solid angle
    double seconds = 0;                                          // of the conversion
};

/// Loads the input and converts it; throws iblab::error for a bad map or size.
envconvert_result run_envconvert(const envconvert_options& options);
nlohmann::json to_json(const envconvert_result& result);

/// `iblab envconvert`: writes `output` (a cube map as a 4:3 horizontal cross) and its .json.
void envconvert_command(const envconvert_options& options);

}  // namespace iblab
