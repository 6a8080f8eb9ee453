// `iblab approx`: the lecture's approximations of a scene, with the precomputation times apart
// from the per-frame shading time in the .json.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "approx/approx_render.h"
#include "scene/scene.h"

namespace iblab {

struct approx_command_options {
    scene_request scene;
    approx_options approx;
    std::string output = "approx.exr";
};

struct approx_command_result {
    approx_command_options options;
    int width = 0, height = 0;  // the film's
    approx_result frame;
};

/// Loads the scene and renders its approximation; throws iblab::error.
approx_command_result run_approx(const approx_command_options& options);
nlohmann::json to_json(const approx_command_result& result);

/// Writes `output` (R, G, B), its preview and `output + ".json"`, all or nothing. Throws iblab::error.
void approx_command(const approx_command_options& options);

}  // namespace iblab
