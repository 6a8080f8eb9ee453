// `iblab approx`: the lecture's approximations of a scene, with the precomputation times apart
// from the per-frame shading time in the .json.
#pragma once

#include <string>

#include "approx/approx_render.h"
#include "renderer/scene.h"

namespace iblab {

struct approx_command_options {
    scene_request scene;
    approx_options approx;
    std::string output = "approx.exr";
};

/// Writes `output` (R, G, B) and `output + ".json"`. Throws iblab::error.
void approx_command(const approx_command_options& options);

}  // namespace iblab
