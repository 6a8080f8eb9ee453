#include "compare/compare_command.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "compare/noise_floor.h"
#include "core/error.h"
#include "core/output_files.h"
#include "core/stopwatch.h"
#include "core/version.h"
#include "renderer/render.h"
#include "renderer/render_command.h"

namespace iblab {

namespace {

using nlohmann::json;

void check_same_size(const image& a, const std::string& a_path, const image& b, const std::string& b_path) {
    if (a.width != b.width || a.height != b.height)
        throw error(a_path, fmt::format("is {}x{}, but {} is {}x{}: the images must be of the same size",
                                        a.width, a.height, b_path, b.width, b.height));
}

// The reference's id layers, each read once, and what their indices are called (the reference
// render's .json, if it is there).
struct reference_ids {
    std::optional<image> mesh, material;
    json names = json::object();

    explicit reference_ids(const std::string& reference)
        : mesh(read_layer(reference, "mesh_id")), material(read_layer(reference, "material_id")) {
        std::ifstream in(reference + ".json");
        if (!in) return;
        json info = json::parse(in, nullptr, false);
        if (info.is_object() && info.contains("ids")) names = info["ids"];
    }
};

struct mask_choice {
    pixel_mask mask;
    std::string description;
};

mask_choice choose_mask(const compare_options& o, const image& reference, const reference_ids& ids_of) {
    size_t pixels = size_t(reference.width) * reference.height;
    if (o.mask == "all") return {pixel_mask(pixels, 1), "every pixel"};
    if (o.mask == "objects") {
        const std::optional<image>& ids = ids_of.mesh ? ids_of.mesh : ids_of.material;
        if (!ids) {
            warn(o.reference +
                 ": no mesh_id or material_id layer (render with --aov mesh_id,material_id): the "
                 "background is included");
            return {pixel_mask(pixels, 1),
                    "every pixel (the reference has no id layers to tell the background)"};
        }
        pixel_mask mask(pixels);
        for (size_t p = 0; p < pixels; ++p) mask[p] = ids->data[p] != id_background;
        return {mask, "every pixel but the pure background (some sample hit an object)"};
    }
    size_t colon = o.mask.find(':');
    std::string kind = o.mask.substr(0, colon),
                what = colon == std::string::npos ? "" : o.mask.substr(colon + 1);
    if ((kind != "material" && kind != "mesh") || what.empty())
        throw error("--mask",
                    "expected objects, all, material:NAME|INDEX or mesh:NAME|INDEX, not '" + o.mask + "'");
    const std::optional<image>& ids = kind == "mesh" ? ids_of.mesh : ids_of.material;
    if (!ids)
        throw error(o.reference, "has no " + kind + "_id layer for --mask " + o.mask +
                                     " (render with --aov mesh_id,material_id)");
    // a name from the reference's .json, else an index
    json names = ids_of.names.value(kind == "material" ? "materials" : "meshes", json::array());
    int index = -1;
    for (size_t i = 0; i < names.size(); ++i)
        if (names[i].is_string() && names[i].get<std::string>() == what) index = int(i);
    if (index < 0) {
        size_t used = 0;
        try {
            index = std::stoi(what, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != what.size() || index < 0)
            throw error("--mask", fmt::format("no {} named '{}' in {}.json", kind, what, o.reference));
    }
    pixel_mask mask(pixels);
    for (size_t p = 0; p < pixels; ++p) mask[p] = ids->data[p] == float(index);
    std::string name = size_t(index) < names.size() && names[size_t(index)].is_string()
                           ? " '" + names[size_t(index)].get<std::string>() + "'"
                           : "";
    return {mask, fmt::format("the pixels whose every sample hit glTF {} {}{}", kind, index, name)};
}

json to_json(const value_errors& e) {
    return {{"mse", e.mse},       {"rmse", e.rmse},
            {"relmse", e.relmse}, {"mae", e.mae},
            {"smape", e.smape},   {"psnr_db", std::isfinite(e.psnr) ? json(e.psnr) : json("inf")}};
}

json to_json(const image_metrics& m) {
    bool hdr = m.flip_kind == dynamic_range::hdr;
    return {{"pixels", m.pixels},
            {"overall", to_json(m.overall)},
            {"R", to_json(m.channel[0])},
            {"G", to_json(m.channel[1])},
            {"B", to_json(m.channel[2])},
            {"psnr_peak", m.psnr_peak},
            {"ssim", m.ssim},
            {"flip",
             {{"kind", to_string(m.flip_kind)},
              {"mean", m.flip_mean},
              {"histogram", m.flip_histogram},
              {"bins", flip_bins},
              {"start_exposure", hdr ? json(m.flip_start_exposure) : json(nullptr)},
              {"stop_exposure", hdr ? json(m.flip_stop_exposure) : json(nullptr)}}}};
}

json to_json(const floored_value& v) {
    return {{"measured", v.measured},
            {"floor", v.floor},
            {"corrected", v.corrected},
            {"standard_error", v.standard_error},
            {"significant", v.significant}};
}

// The value below which `fraction` of the mask's values lie.
float percentile(const image& values, const pixel_mask& mask, double fraction) {
    std::vector<float> v;
    for (size_t p = 0; p < mask.size(); ++p)
        if (mask[p]) v.push_back(values.data[p]);
    if (v.empty()) return 1;
    size_t k = std::min(v.size() - 1, size_t(fraction * double(v.size())));
    std::nth_element(v.begin(), v.begin() + long(k), v.end());
    return v[k];
}

}  // namespace

compare_image load_compare_image(const std::string& path) {
    if (!is_ldr_file(path)) return {load_beauty(path), std::nullopt, "linear (floating point), as stored"};
    ldr_image ldr = read_ldr_image(path);
    std::string decoding =
        fmt::format("{}-bit {} (colour space {}) decoded to linear; LDR-FLIP on the sRGB-encoded values",
                    ldr.bits, describe_transfer(ldr.transfer, ldr.gamma),
                    ldr.colour_space.empty() ? "not given: sRGB assumed" : "'" + ldr.colour_space + "'");
    return {std::move(ldr.linear), std::move(ldr.encoded), decoding};
}

compare_image as_preview(const compare_image& hdr) {
    compare_image out{image(), preview_image(hdr.linear), ""};
    out.linear = *out.encoded;
    for (size_t i = 0; i < out.encoded->data.size(); ++i) {
        float& e = out.encoded->data[i];
        // the 8 bits of the PNG preview, back to float as OpenImageIO reads them
        e = std::round(e * 255) * (1.0f / 255);
        out.linear.data[i] = linear_from_srgb(e);
    }
    out.decoding = hdr.decoding +
                   "; tone-mapped as iblab's PNG preview (clamp to [0, 1], sRGB transfer, 8 bits) to "
                   "compare with an LDR image, then decoded to linear";
    return out;
}

image error_image(const image& test, const image& reference, const metric_maps& maps, error_map_kind kind) {
    if (kind == error_map_kind::flip) return maps.flip.error;
    image out(test.width, test.height, 1);
    for (size_t p = 0; p < out.data.size(); ++p) {
        float sum = 0;
        for (size_t c = 0; c < 3; ++c) {
            float t = test.data[p * 3 + c], r = reference.data[p * 3 + c];
            sum += kind == error_map_kind::absolute
                       ? std::abs(t - r)
                       : std::abs(t - r) / std::sqrt(r * r + float(relmse_epsilon));
        }
        out.data[p] = sum / 3;
    }
    return out;
}

compare_result run_compare(const compare_options& o) {
    namespace fs = std::filesystem;
    auto start = stopwatch_clock::now();
    if (fs::path(o.output).extension() != ".json") throw error(o.output, "the report must be a .json file");
    if (!o.map.empty() && fs::path(o.map).extension() != ".png")
        throw error(o.map, "the map must be a .png file");
    if (o.colour_map != "inferno" && o.colour_map != "magma")
        throw error("--colormap", "expected inferno or magma, not '" + o.colour_map + "'");
    check_outputs_apart({o.output, o.map}, {o.test, o.reference, o.reference_b});
    compare_image test = load_compare_image(o.test), reference = load_compare_image(o.reference);
    check_same_size(test.linear, o.test, reference.linear, o.reference);
    std::optional<compare_image> half_b;
    if (!o.reference_b.empty()) {
        half_b = load_compare_image(o.reference_b);
        check_same_size(half_b->linear, o.reference_b, reference.linear, o.reference);
    }
    // an LDR image against an HDR one: the HDR one as its PNG preview
    const bool ldr = test.encoded || reference.encoded || (half_b && half_b->encoded);
    if (ldr) {
        for (compare_image* im : {&test, &reference})
            if (!im->encoded) *im = as_preview(*im);
        if (half_b && !half_b->encoded) *half_b = as_preview(*half_b);
    }
    reference_ids ids(o.reference);

    compare_result r;
    r.options = o;
    r.width = test.linear.width;
    r.height = test.linear.height;
    r.test_decoding = test.decoding;
    r.reference_decoding = reference.decoding;
    mask_choice mask = choose_mask(o, reference.linear, ids);
    r.mask = mask.mask;
    r.mask_description = mask.description;
    r.mask_pixels = size_t(std::count(r.mask.begin(), r.mask.end(), uint8_t(1)));
    if (r.mask_pixels == 0) throw error("--mask", "'" + o.mask + "' selects no pixel of " + o.reference);

    // the ground truth: the reference, or the average of its two halves
    compare_image truth = reference;
    if (half_b) {
        truth.linear = average_of(reference.linear, half_b->linear);
        if (ldr) {
            truth.encoded = truth.linear;
            for (float& v : truth.encoded->data) v = srgb_from_linear(v);
        }
    }
    const image& t = test.linear;
    const image& g = truth.linear;
    metric_maps maps =
        ldr ? compute_ldr_metric_maps(t, g, *test.encoded, *truth.encoded) : compute_metric_maps(t, g);
    r.metrics = metrics_over(t, g, maps, r.mask);
    // the largest difference in the mask, of both images zeroed outside it
    image t0 = t, g0 = g;
    for (size_t p = 0; p < r.mask.size(); ++p)
        if (!r.mask[p])
            for (size_t c = 0; c < 3; ++c) t0.data[p * 3 + c] = g0.data[p * 3 + c] = 0;
    r.largest = compare_images(t0, g0);

    // per material, where the reference has the layer
    if (const std::optional<image>& materials = ids.material) {
        json names = ids.names.value("materials", json::array());
        std::map<int, size_t> seen;
        for (size_t p = 0; p < r.mask.size(); ++p)
            if (r.mask[p] && materials->data[p] >= 0) ++seen[int(materials->data[p])];
        for (auto [index, count] : seen) {
            pixel_mask only(r.mask.size());
            for (size_t p = 0; p < only.size(); ++p)
                only[p] = r.mask[p] && materials->data[p] == float(index);
            r.per_material.push_back({index,
                                      size_t(index) < names.size() ? names[size_t(index)] : json(nullptr),
                                      metrics_over(t, g, maps, only)});
        }
    }
    if (half_b) r.floor = noise_floor(t, reference.linear, half_b->linear, r.mask);
    if (!o.map.empty()) {
        r.map = error_image(t, g, maps, o.map_kind);
        r.map_top = o.map_kind == error_map_kind::flip ? 1.0f
                    : o.map_max                        ? *o.map_max
                                                       : percentile(r.map, r.mask, 0.99);
        if (!(r.map_top > 0)) r.map_top = 1;
    }
    r.seconds = seconds_since(start);
    return r;
}

namespace {

std::string flip_name(dynamic_range kind) {
    return kind == dynamic_range::ldr ? "LDR-FLIP" : "HDR-FLIP";
}

std::string map_description(const compare_result& r) {
    switch (r.options.map_kind) {
        case error_map_kind::relative: return "relative error |t - r| / sqrt(r^2 + 0.01)";
        case error_map_kind::absolute: return "absolute error |t - r|";
        case error_map_kind::flip: return flip_name(r.metrics.flip_kind);
    }
    return "?";
}

std::string map_caption(const compare_result& r) {
    const compare_options& o = r.options;
    return fmt::format("{}, {}{}", map_description(r), o.colour_map,
                       o.map_kind != error_map_kind::flip && !o.map_max ? ", top: 99th percentile" : "");
}

}  // namespace

json to_json(const compare_result& r) {
    const compare_options& o = r.options;
    bool ldr = r.metrics.flip_kind == dynamic_range::ldr;
    json report = {
        {"program", "iblab compare"},
        {"version", IBLAB_VERSION},
        {"test", o.test},
        {"reference", o.reference},
        {"decoding", {{"test", r.test_decoding}, {"reference", r.reference_decoding}}},
        {"film", {{"width", r.width}, {"height", r.height}}},
        {"mask",
         {{"option", o.mask},
          {"description", r.mask_description},
          {"pixels", r.mask_pixels},
          {"of", r.mask.size()}}},
        {"metrics", to_json(r.metrics)},
        {"largest_difference",
         {{"value", r.largest.value},
          {"x", r.largest.x},
          {"y", r.largest.y},
          {"channel", std::string(1, "RGB"[r.largest.channel])}}},
        {"definitions",
         {{"relmse", "mean((t - r)^2 / (r^2 + 0.01))"},
          {"smape", "mean(2 |t - r| / (|t| + |r|)), 0 where both are 0, in [0, 2]"},
          {"psnr", "10 log10(peak^2 / mse), the peak being the reference's largest value in the mask"},
          {"ssim", ldr ? "Wang et al. 2004 (Gaussian window sigma 1.5, 11 x 11, K1 0.01, K2 0.03, L 1) on "
                         "luminance (Rec. 709) of the linear values, clamped to [0, 1] and sRGB-encoded"
                       : "Wang et al. 2004 (Gaussian window sigma 1.5, 11 x 11, K1 0.01, K2 0.03, L 1) on "
                         "luminance (Rec. 709) tone-mapped by y / (1 + y) and the sRGB transfer"},
          {"flip", ldr ? "LDR-FLIP (Andersson et al. 2020) of the sRGB-encoded values in [0, 1], as NVIDIA's "
                         "flip treats LDR images (no exposures, no tone map), 67 pixels per degree; "
                         "histogram: fraction of the mask's pixels per bin of width 1 / bins"
                       : "HDR-FLIP (Andersson et al. 2020, 2021), 67 pixels per degree, exposures from the "
                         "reference; histogram: fraction of the mask's pixels per bin of width 1 / bins"},
          {"values", ldr ? "the value metrics compare linear values: LDR files decoded with their "
                           "transfer function (see decoding)"
                         : "the value metrics compare the files' linear values"},
          {"overall", "over the three channels of every pixel in the mask"}}},
        {"seconds", r.seconds},
    };
    if (!r.per_material.empty()) {
        json rows = json::array();
        for (const material_metrics& mm : r.per_material)
            rows.push_back({{"material", mm.material},
                            {"name", mm.name},
                            {"pixels", mm.metrics.pixels},
                            {"rmse", mm.metrics.overall.rmse},
                            {"relmse", mm.metrics.overall.relmse},
                            {"smape", mm.metrics.overall.smape},
                            {"ssim", mm.metrics.ssim},
                            {"flip_mean", mm.metrics.flip_mean}});
        report["per_material"] = rows;
    }
    if (const std::optional<noise_floor_report>& floor = r.floor) {
        report["reference_b"] = o.reference_b;
        report["noise_floor"] = {
            {"reference", "the average of the two halves"},
            {"method",
             "per pixel (t - R)^2 - (A - B)^2 / 4 is unbiased for the squared error against the noise-free "
             "reference; significant: its mean exceeds 3 standard errors (pixels as independent samples)"},
            {"mse", to_json(floor->mse)},
            {"relmse", to_json(floor->relmse)},
            {"rmse_corrected", floor->rmse_corrected},
            {"relative_rms_corrected", floor->relative_rms_corrected},
            {"relative_rms_floor", floor->relative_rms_floor},
            {"mae_floor", floor->mae_floor},
            {"ssim_between_halves", floor->ssim_halves},
            {"flip_between_halves", floor->flip_halves},
            {"significant", floor->significant},
            {"verdict",
             floor->significant
                 ? fmt::format("the approximation is {:.3g}% off (relative RMS, noise removed); the "
                               "reference's own noise is {:.3g}%",
                               100 * floor->relative_rms_corrected, 100 * floor->relative_rms_floor)
                 : fmt::format("the reference is too noisy to say: its own noise ({:.3g}% relative "
                               "RMS) hides the approximation's error",
                               100 * floor->relative_rms_floor)}};
    }
    if (!o.map.empty())
        report["map"] = {{"file", o.map},
                         {"kind", map_description(r)},
                         {"colour_map", o.colour_map},
                         {"range", {0, r.map_top}}};
    return report;
}

void compare_command(const compare_options& o) {
    auto start = stopwatch_clock::now();
    compare_result r = run_compare(o);
    json report = to_json(r);
    std::vector<output_file> files;
    if (!o.map.empty())
        files.push_back({o.map, [&](const std::string& p) {
                             write_false_colour_png(p, r.map, r.mask, 0, r.map_top, o.colour_map,
                                                    map_caption(r));
                         }});
    files.push_back({o.output, [&](const std::string& p) {
                         report["seconds"] = seconds_since(start);
                         write_text(p, report.dump(2) + "\n");
                     }});
    write_outputs(files);
    const image_metrics& m = r.metrics;
    fmt::print("{} pixels: RMSE {:.4g}, relMSE {:.4g}, SMAPE {:.4g}, SSIM {:.4f}, {} {:.4f}\n", r.mask_pixels,
               m.overall.rmse, m.overall.relmse, m.overall.smape, m.ssim, flip_name(m.flip_kind),
               m.flip_mean);
    if (r.floor) fmt::print("{}\n", report["noise_floor"]["verdict"].get<std::string>());
}

}  // namespace iblab
