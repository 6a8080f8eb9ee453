#include "renderer/image.h"

#include <OpenImageIO/imageio.h>
#include <fmt/core.h>

#include <algorithm>
#include <filesystem>

#include "renderer/error.h"
#include "renderer/memory_limit.h"

namespace iblab {

namespace {

// Every channel of the file's first subimage as float, and the channels' names.
image read_all(const std::string& path, std::vector<std::string>* channel_names) {
    auto input = OIIO::ImageInput::open(path);
    if (!input) throw error(path, "cannot read image (" + OIIO::geterror() + ")");
    const OIIO::ImageSpec& spec = input->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) throw error(path, "image has no pixels");
    // before allocating: a header can claim any size
    check_memory(path, fmt::format("a {}x{} image of {} channels", spec.width, spec.height, spec.nchannels),
                 double(spec.width) * double(spec.height) * double(spec.nchannels) * 4 * 2);
    // an uncompressed format holds every pixel in the file (at least a bit a channel: PBM); a
    // header that declares more is refused before allocating (a 48-byte PFM declaring 8000x4000
    // took 20 s and 400 MB to fail under ASan: the environment map fuzzer's 1 exec/s)
    std::error_code ec;
    double file_bits = double(std::filesystem::file_size(path, ec)) * 8;
    if (std::string(input->format_name()) == "pnm" && !ec &&
        file_bits < double(spec.width) * double(spec.height) * double(spec.nchannels))
        throw error(path, fmt::format("the file is too short for the {}x{} pixels its header declares",
                                      spec.width, spec.height));
    image result(spec.width, spec.height, spec.nchannels);
    if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, result.data.data())) {
        std::string why = input->geterror();
        throw error(path, "cannot decode image (" + (why.empty() ? "truncated or corrupt" : why) + ")");
    }
    if (channel_names) *channel_names = spec.channelnames;
    return result;
}

}  // namespace

image read_image(const std::string& path) {
    return read_all(path, nullptr);
}

std::optional<image> read_layer(const std::string& path, const std::string& name) {
    std::vector<std::string> channels;
    image all = read_all(path, &channels);
    auto index = [&](const std::string& channel) {
        std::string full = name.empty() ? channel : name + "." + channel;
        auto it = std::find(channels.begin(), channels.end(), full);
        return it == channels.end() ? -1 : int(it - channels.begin());
    };
    std::vector<int> picked{index("R"), index("G"), index("B")};
    if (std::find(picked.begin(), picked.end(), -1) != picked.end()) picked = {index("Y")};
    if (picked[0] < 0) return std::nullopt;
    image result(all.width, all.height, int(picked.size()));
    for (size_t p = 0; p < size_t(all.width) * all.height; ++p)
        for (size_t c = 0; c < picked.size(); ++c)
            result.data[p * picked.size() + c] = all.data[p * size_t(all.channels) + size_t(picked[c])];
    return result;
}

void write_exr(const std::string& path, const std::vector<image_layer>& layers) {
    IBLAB_CHECK(!layers.empty());
    int width = layers[0].pixels->width, height = layers[0].pixels->height;
    std::vector<std::string> names;
    for (const image_layer& layer : layers) {
        IBLAB_CHECK(layer.pixels->width == width && layer.pixels->height == height);
        std::string prefix = layer.name.empty() ? "" : layer.name + ".";
        if (layer.pixels->channels == 1) {
            names.push_back(prefix + "Y");
        } else {
            IBLAB_CHECK(layer.pixels->channels == 3);
            for (const char* c : {"R", "G", "B"}) names.push_back(prefix + c);
        }
    }
    // Interleave every layer's channels into one buffer.
    int total = int(names.size());
    std::vector<float> pixels(size_t(width) * height * total);
    for (size_t p = 0; p < size_t(width) * height; ++p) {
        int offset = 0;
        for (const image_layer& layer : layers) {
            int c = layer.pixels->channels;
            for (int k = 0; k < c; ++k) pixels[p * total + offset + k] = layer.pixels->data[p * c + k];
            offset += c;
        }
    }
    OIIO::ImageSpec spec(width, height, total, OIIO::TypeDesc::FLOAT);
    spec.channelnames = names;
    spec.attribute("compression", "zip");
    auto output = OIIO::ImageOutput::create("openexr");
    if (!output || !output->open(path, spec))
        throw error(path, "cannot write EXR (" + OIIO::geterror() + ")");
    if (!output->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) || !output->close())
        throw error(path, "cannot write EXR (" + output->geterror() + ")");
}

void write_png(const std::string& path, const image& rgb, const std::string& description) {
    IBLAB_CHECK(rgb.channels == 3);
    OIIO::ImageSpec spec(rgb.width, rgb.height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("ImageDescription", description);
    auto output = OIIO::ImageOutput::create("png");
    if (!output || !output->open(path, spec))
        throw error(path, "cannot write PNG (" + OIIO::geterror() + ")");
    // OIIO converts float in [0, 1] to 8 bits with rounding.
    if (!output->write_image(OIIO::TypeDesc::FLOAT, rgb.data.data()) || !output->close())
        throw error(path, "cannot write PNG (" + output->geterror() + ")");
}

}  // namespace iblab
