// Float images and their files. The only file of the renderer that touches OpenImageIO.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace iblab {

/// Interleaved float pixels, row 0 at the top.
struct image {
    int width = 0, height = 0, channels = 0;
    std::vector<float> data;

    image() = default;
    image(int w, int h, int c) : width(w), height(h), channels(c), data(size_t(w) * h * c, 0.0f) {}
    float& at(int x, int y, int c) { return data[(size_t(y) * width + x) * channels + c]; }
    float at(int x, int y, int c) const { return data[(size_t(y) * width + x) * channels + c]; }
};

/// A named group of channels in an EXR file: `name.R`, `name.G`, `name.B` (or `name.Y` for a
/// one-channel layer). The beauty layer has an empty name and plain R, G, B.
struct image_layer {
    std::string name;
    const image* pixels;
};

/// What a file says of its pixels besides their values.
struct image_file_info {
    std::vector<std::string> channel_names;
    std::string colour_space;     // OpenImageIO's "oiio:ColorSpace"; empty where the file names none
    int bits_per_sample = 0;      // in the file
    bool floating_point = false;  // half, float or double samples (else integers)
};

/// Reads any file OpenImageIO reads as float, integer samples mapped to [0, 1] (no colour
/// conversion), and what the file says of them. A header that declares more than the file holds
/// or the machine has is refused before allocating. Throws iblab::error naming the file.
image read_image(const std::string& path, image_file_info* info = nullptr);

/// The header's part of read_image: opens and checks the file, reads no pixels.
image_file_info read_image_info(const std::string& path);

/// One layer of a file written by write_exr: "" the beauty (R, G, B), else `name.R/G/B` or
/// `name.Y`. Empty if the file has no such layer; throws iblab::error if it cannot be read.
std::optional<image> read_layer(const std::string& path, const std::string& name);

/// Writes float32 OpenEXR with the given layers (all of the same size) to exactly `path`,
/// whatever its extension.
void write_exr(const std::string& path, const std::vector<image_layer>& layers);

/// Writes an 8-bit PNG to exactly `path`, with `description` stored as its ImageDescription.
void write_png(const std::string& path, const image& rgb, const std::string& description);

}  // namespace iblab
