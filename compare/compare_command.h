// `iblab compare`: how far an approximation's image is from the ground truth, over a mask, with
// the reference's own noise taken out when two independent halves of it are given.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compare/image_ops.h"
#include "compare/metrics.h"
#include "compare/noise_floor.h"
#include "core/enum_names.h"

namespace iblab {

enum class error_map_kind { relative, absolute, flip };
inline constexpr std::array error_map_kind_names = {"relative", "absolute", "flip"};
template <>
inline constexpr auto& enum_names<error_map_kind> = error_map_kind_names;

struct compare_options {
    std::string test, reference;
    std::string reference_b;  // the other independent half of the reference: the noise floor
    std::string output = "report.json";
    std::string map;  // the error map's PNG; empty: none
    error_map_kind map_kind = error_map_kind::relative;
    std::optional<float> map_max;  // the colour bar's top; default: the 99th percentile of the mask
    std::string colour_map = "inferno";
    // "objects" (every pixel that is not pure background: the default), "all", or
    // "material:NAME|INDEX", "mesh:NAME|INDEX" from the reference's id layers
    std::string mask = "objects";
};
using compare_command_options = compare_options;

/// An input of compare: linear values for the value metrics and, for a display-referred (LDR)
/// comparison, the sRGB-encoded values LDR-FLIP sees.
struct compare_image {
    image linear;
    std::optional<image> encoded;  // set for LDR comparisons
    std::string decoding;          // how the file's values became these, for the report
};

/// One file as compare reads it: float files (EXR, HDR, float TIFF) are linear HDR; integer
/// files (8- and 16-bit PNG, JPEG, TIFF) are decoded to linear with their colour space (sRGB
/// where the file says nothing). Throws iblab::error naming the file.
compare_image load_compare_image(const std::string& path);

/// An HDR image made comparable with an LDR one, as `iblab render`'s PNG preview is made: clamped
/// to [0, 1], sRGB-encoded, rounded to 8 bits; then decoded to linear for the value metrics.
compare_image as_preview(const compare_image& hdr);

struct material_metrics {
    int material = 0;
    nlohmann::json name;  // from the reference's .json, or null
    image_metrics metrics;
};

struct compare_result {
    compare_options options;
    int width = 0, height = 0;
    std::string test_decoding, reference_decoding;
    pixel_mask mask;
    std::string mask_description;
    size_t mask_pixels = 0;
    image_metrics metrics;
    largest_difference largest;
    std::vector<material_metrics> per_material;  // where the reference has a material_id layer
    std::optional<noise_floor_report> floor;
    image map;  // the one-channel error map (options.map set), and its colour bar's top
    float map_top = 1;
    double seconds = 0;
};

/// The one-channel per-pixel error a map shows: relative sqrt((t - r)^2 / (r^2 + 0.01)) or
/// absolute |t - r|, each the mean over the channels, or the FLIP map.
image error_image(const image& test, const image& reference, const metric_maps& maps, error_map_kind kind);

/// Reads the files and measures; writes nothing. Throws iblab::error naming the file and the
/// problem (sizes that differ, a missing layer, a non-finite pixel, an unknown mask).
compare_result run_compare(const compare_options& options);

/// The report: every number of the result once, with the definitions.
nlohmann::json to_json(const compare_result& result);

/// run_compare, then writes `output` (and the map) all or nothing and prints one line.
void compare_command(const compare_options& options);

}  // namespace iblab
