// `iblab render`: load a scene, render it, write the image, its .json and a PNG preview; with
// checkpoints (--checkpoint, --resume) and sample ranges (--sample-range) for `iblab merge`.
#pragma once

#include <atomic>
#include <nlohmann/json.hpp>
#include <string>

#include "core/output_files.h"
#include "renderer/render.h"
#include "scene/scene.h"

namespace iblab {

struct render_command_options {
    scene_request scene;
    render_options render;
    std::string output = "out.exr";
    std::string checkpoint;        // the state written every checkpoint_every seconds; "": none
    double checkpoint_every = 60;  // seconds
    std::string resume;            // a checkpoint to continue; "": start afresh
};

struct render_command_result {
    render_result render;
    nlohmann::json info;   // the .json beside the image: what was run, what it measured
    bool complete = true;  // every sample of the range was rendered (not stopped by SIGINT)
};

/// "A:B" (0 <= A < B): the sample indices A .. B-1. Throws iblab::error naming --sample-range.
std::pair<int, int> parse_sample_range(const std::string& text);

/// 16 hex digits of FNV-1a over what the scene renders: geometry, materials, textures, lights,
/// camera, map.
std::string scene_fingerprint(const scene& s);

/// What a render is of: scene (its path and a fingerprint of its content), film, seed, options
/// and spp. Partial renders and checkpoints carry it; parts that differ in it do not merge.
nlohmann::json render_identity(const scene& s, const render_command_options& options);

/// Loads, checks and renders; writes nothing (after_pass may: checkpoints). Throws iblab::error.
render_command_result run_render(const render_command_options& options, const render_hooks& hooks = {});

/// Writes `output` (EXR: beauty and layers), `output + ".json"` and the preview (`.png` in
/// place of the extension), all or nothing; a sample range also `output + ".state"` (its sums,
/// for iblab merge). SIGINT stops after the pass in flight and writes what it has, and the
/// checkpoint. Throws iblab::error.
void render_command(const render_command_options& options);

/// The image files of a render: the EXR with every layer, its .json (info) and the preview.
std::vector<output_file> render_outputs(const std::string& output, const render_result& r,
                                        const nlohmann::json& info);

/// The tone-mapped preview: clamp to [0, 1], then the sRGB transfer function.
image preview_image(const image& linear_rgb);

/// The preview of an EXR output as an output file: `.png` in place of the extension, its
/// description saying how it was tone-mapped.
output_file preview_output(const std::string& output, const image& beauty);

/// The first key at which two identities differ ("" if none).
std::string identity_difference(const nlohmann::json& a, const nlohmann::json& b);

}  // namespace iblab
