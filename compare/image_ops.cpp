#include "compare/image_ops.h"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.h"
#include "core/openimageio_module.h"

namespace iblab {

namespace {

// fonts-dejavu-core, one of the packages the Makefile installs
constexpr const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// OpenImageIO's colour space names (PNG: sRGB, linear or GammaX.Y from the sRGB and gAMA chunks;
// JPEG: sRGB; TIFF and others: what the file says, often nothing) as a transfer function.
transfer_function transfer_of(const std::string& path, const std::string& name, double& gamma) {
    std::string n = lower(name);
    if (n.empty() || n == "srgb" || n == "srgb_rec709_scene" || n == "srgb_texture" || n == "srgb_display")
        return transfer_function::srgb;
    if (n == "linear" || n == "lin_srgb" || n == "lin_rec709" || n == "scene_linear" || n == "raw")
        return transfer_function::linear;
    if (n == "rec709") return transfer_function::rec709;
    if (n.starts_with("gamma")) {
        try {
            size_t used = 0;
            gamma = std::stod(n.substr(5), &used);
            if (used == n.size() - 5 && gamma > 0 && std::isfinite(gamma)) return transfer_function::gamma;
        } catch (const std::exception&) {
        }
    }
    throw error(path, "its colour space '" + name +
                          "' is not one iblab decodes (sRGB, linear, GammaX.Y or Rec709): convert it to "
                          "sRGB or to a linear EXR");
}

}  // namespace

float linear_from_srgb(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float srgb_from_linear(float c) {
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
}

std::string describe_transfer(transfer_function t, double gamma) {
    switch (t) {
        case transfer_function::srgb: return "sRGB (IEC 61966-2-1)";
        case transfer_function::linear: return "linear";
        case transfer_function::gamma: return fmt::format("gamma {:g}", gamma);
        case transfer_function::rec709: return "Rec. 709 (ITU-R BT.709 OETF)";
    }
    return "?";
}

bool is_ldr_file(const std::string& path) {
    return !read_image_info(path).floating_point;
}

ldr_image read_ldr_image(const std::string& path) {
    image_file_info info;
    image all = read_image(path, &info);  // integers mapped to [0, 1]
    ldr_image out;
    out.colour_space = info.colour_space;
    out.transfer = transfer_of(path, out.colour_space, out.gamma);
    out.bits = info.bits_per_sample;
    const int grey = all.channels < 3;
    out.linear = out.encoded = image(all.width, all.height, 3);
    for (size_t p = 0; p < size_t(all.width) * all.height; ++p)
        for (size_t c = 0; c < 3; ++c) {
            float v = std::clamp(all.data[p * size_t(all.channels) + (grey ? 0 : c)], 0.0f, 1.0f), linear = v;
            switch (out.transfer) {
                case transfer_function::srgb: linear = linear_from_srgb(v); break;
                case transfer_function::linear: break;
                case transfer_function::gamma: linear = float(std::pow(double(v), out.gamma)); break;
                case transfer_function::rec709:  // the inverse of BT.709's OETF
                    linear = v < 0.081f ? v / 4.5f : float(std::pow((double(v) + 0.099) / 1.099, 1 / 0.45));
                    break;
            }
            out.linear.data[p * 3 + c] = linear;
            out.encoded.data[p * 3 + c] =
                out.transfer == transfer_function::srgb ? v : srgb_from_linear(linear);
        }
    return out;
}

largest_difference compare_images(const image& a, const image& b) {
    IBLAB_CHECK(a.width == b.width && a.height == b.height && a.channels == b.channels);
    largest_difference largest;  // the first of equal differences, in rows, pixels, channels
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < a.channels; ++c)
                if (float d = std::abs(a.at(x, y, c) - b.at(x, y, c)); double(d) > largest.value)
                    largest = {double(d), x, y, c};
    return largest;
}

void write_false_colour_png(const std::string& path, const image& values, const std::vector<uint8_t>& shown,
                            float lo, float hi, const std::string& colour_map, const std::string& caption) {
    IBLAB_CHECK(values.channels == 1 && shown.size() == values.data.size());
    const int w = values.width, h = values.height, bar_panel = 96, caption_height = 20;
    const int height = std::max(h, 120) + caption_height;
    float range = hi > lo ? hi - lo : 1;
    // the map, and a colour bar from hi at the top to lo at the bottom, as values in [0, 1]
    image unit(w + bar_panel, height, 1);
    const int bar_x0 = w + 10, bar_x1 = w + 28, bar_y0 = 8, bar_y1 = height - caption_height - 8;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            unit.at(x, y, 0) = std::clamp((values.at(x, y, 0) - lo) / range, 0.0f, 1.0f);
    for (int y = bar_y0; y <= bar_y1; ++y)
        for (int x = bar_x0; x <= bar_x1; ++x) unit.at(x, y, 0) = float(bar_y1 - y) / float(bar_y1 - bar_y0);
    const openimageio::module_functions& oiio = openimageio::module();
    image rgb;
    try {
        rgb = oiio.colour_map(unit, colour_map);
    } catch (const error& e) {
        throw error(path, e.what());
    }
    // grey where nothing is shown (masked out, or outside the map and the bar)
    const float grey[3] = {0.25f, 0.25f, 0.25f}, white[3] = {1, 1, 1};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < w + bar_panel; ++x) {
            bool in_map = x < w && y < h && shown[size_t(y) * w + x];
            bool in_bar = x >= bar_x0 && x <= bar_x1 && y >= bar_y0 && y <= bar_y1;
            if (!in_map && !in_bar)
                for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = grey[c];
        }
    auto text = [&](int x, int y, const std::string& s) {
        try {
            oiio.draw_text(rgb, x, y, s, 12, font, white);
        } catch (const error& e) {
            throw error(path, e.what());
        }
    };
    text(bar_x1 + 6, bar_y0 + 9, fmt::format("{:.3g}", hi));
    text(bar_x1 + 6, (bar_y0 + bar_y1) / 2 + 4, fmt::format("{:.3g}", (lo + hi) / 2));
    text(bar_x1 + 6, bar_y1, fmt::format("{:.3g}", lo));
    text(4, height - 6, caption);
    write_png(path, rgb, caption);
}

}  // namespace iblab
