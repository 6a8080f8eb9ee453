// Images as compare/ takes them: display-referred (LDR) files decoded by their colour space (the
// file read by core/image.h), the largest difference of two images, and error maps in
// OpenImageIO's perceptually uniform colour maps (through core/openimageio_module.h).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/enum_names.h"
#include "core/image.h"

namespace iblab {

/// The transfer function of a display-referred file, from OpenImageIO's "oiio:ColorSpace" (sRGB
/// where the file says nothing).
enum class transfer_function { srgb, linear, gamma, rec709 };
inline constexpr std::array transfer_function_names = {"srgb", "linear", "gamma", "rec709"};
template <>
inline constexpr auto& enum_names<transfer_function> = transfer_function_names;

/// A display-referred image (8- or 16-bit PNG, JPEG, TIFF ...) as compare uses it.
struct ldr_image {
    image linear;   // RGB decoded to linear, for the value metrics
    image encoded;  // RGB in [0, 1], sRGB-encoded: what LDR-FLIP compares
    transfer_function transfer = transfer_function::srgb;
    double gamma = 2.2;        // transfer == gamma: linear = encoded^gamma
    int bits = 8;              // per channel, in the file
    std::string colour_space;  // as the file (OpenImageIO) names it; empty: none given
};

/// True if the file's pixels are integers (an LDR, display-referred image), false for float or
/// half (linear HDR). Throws iblab::error if it cannot be opened.
bool is_ldr_file(const std::string& path);

/// Reads an LDR file's first three channels (a grey image's one channel thrice; alpha ignored),
/// decodes them to linear with the file's transfer function, and keeps the sRGB-encoded values.
/// Throws iblab::error naming the file (unreadable, or a colour space iblab does not decode).
ldr_image read_ldr_image(const std::string& path);

/// The inverse of the sRGB transfer function (IEC 61966-2-1) and the function itself.
float linear_from_srgb(float encoded);
float srgb_from_linear(float linear);

/// "sRGB", "linear", "gamma 2.2", "Rec. 709": the transfer function's name for a report.
std::string describe_transfer(transfer_function t, double gamma);

/// The largest absolute difference of two images of the same size and channels, and where
/// (the first of equal ones, in rows, then pixels, then channels).
struct largest_difference {
    double value = 0;
    int x = 0, y = 0, channel = 0;
};
largest_difference compare_images(const image& a, const image& b);

/// A one-channel image in false colour (OpenImageIO's color_map, "inferno" or "magma") over
/// [lo, hi], pixels where `shown` is 0 in grey, with a colour bar and its values on the right and
/// `caption` beneath; written as an 8-bit PNG with the caption as its description. Throws
/// iblab::error.
void write_false_colour_png(const std::string& path, const image& values, const std::vector<uint8_t>& shown,
                            float lo, float hi, const std::string& colour_map, const std::string& caption);

}  // namespace iblab
