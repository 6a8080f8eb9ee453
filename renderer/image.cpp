#include "renderer/image.h"

#include <OpenImageIO/imageio.h>
#include <fmt/core.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "renderer/error.h"
#include "renderer/memory_limit.h"

namespace iblab {

namespace {

// OpenEXR 3.1 allocates what a header attribute declares before reading it: a 1.6 KB file whose
// string attribute claims 1.3 GB took 1.4 GB of memory to fail (the environment-map fuzzer's
// timeouts). Walks the headers (a multi-part file has several, the list ends with an empty one)
// and refuses an attribute larger than the rest of the file. A header that ends early is left to
// OpenEXR, which names it.
void check_exr_attribute_sizes(const std::string& path) {
    std::ifstream file(path, std::ios::binary);
    char magic[4] = {};
    if (!file.read(magic, 4) || std::memcmp(magic, "\x76\x2f\x31\x01", 4) != 0) return;
    std::error_code ec;
    auto size = std::filesystem::file_size(path, ec);
    if (ec) return;
    uint32_t version = 0;
    if (!file.read(reinterpret_cast<char*>(&version), 4)) return;
    const bool multipart = version & 0x1000;
    auto read_name = [&](std::string& name) {  // at most 255 bytes and a NUL (long names)
        name.clear();
        for (char c; file.get(c);) {
            if (c == '\0') return true;
            if (name.size() == 255) return false;
            name += c;
        }
        return false;
    };
    std::string name, type;
    for (bool first = true;; first = false) {  // each header
        if (!read_name(name)) return;
        if (name.empty() && (!multipart || !first)) return;  // the end of the header list
        for (; !name.empty(); ) {                              // each attribute of this header
            int32_t declared = 0;
            if (!read_name(type) || !file.read(reinterpret_cast<char*>(&declared), 4)) return;
            auto at = uint64_t(file.tellg());
            if (declared < 0 || uint64_t(declared) > size - std::min<uint64_t>(size, at))
                throw error(path, fmt::format("its header's attribute '{}' declares {} bytes, more than the file "
                                              "holds (truncated or corrupt)", name, declared));
            file.seekg(declared, std::ios::cur);
            if (!read_name(name)) return;
        }
        if (!multipart) return;
    }
}

// Opens a file and checks what its header declares before anything is allocated for it.
std::unique_ptr<OIIO::ImageInput> open_checked(const std::string& path) {
    check_exr_attribute_sizes(path);
    auto input = OIIO::ImageInput::open(path);
    if (!input) throw error(path, "cannot read image (" + OIIO::geterror() + ")");
    const OIIO::ImageSpec& spec = input->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) throw error(path, "image has no pixels");
    // before allocating: a header can claim any size
    check_memory(path, fmt::format("a {}x{} image of {} channels", spec.width, spec.height, spec.nchannels),
                 double(spec.width) * double(spec.height) * double(spec.nchannels) * 4 * 2);
    // an uncompressed format holds every pixel in the file (at least a bit a channel: PBM); a
    // header that declares more is refused before allocating (a 48-byte PFM declaring 8000x4000
    // took 20 s and 400 MB to fail under ASan)
    std::error_code ec;
    double file_bits = double(std::filesystem::file_size(path, ec)) * 8;
    if (std::string(input->format_name()) == "pnm" && !ec &&
        file_bits < double(spec.width) * double(spec.height) * double(spec.nchannels))
        throw error(path, fmt::format("the file is too short for the {}x{} pixels its header declares",
                                      spec.width, spec.height));
    return input;
}

image_file_info info_of(const OIIO::ImageSpec& spec) {
    image_file_info info;
    info.channel_names = spec.channelnames;
    info.colour_space = spec.get_string_attribute("oiio:ColorSpace");
    info.bits_per_sample = spec.get_int_attribute("oiio:BitsPerSample", int(spec.format.size()) * 8);
    auto base = OIIO::TypeDesc::BASETYPE(spec.format.basetype);
    info.floating_point = base == OIIO::TypeDesc::FLOAT || base == OIIO::TypeDesc::HALF ||
                          base == OIIO::TypeDesc::DOUBLE;
    return info;
}

}  // namespace

image_file_info read_image_info(const std::string& path) {
    return info_of(open_checked(path)->spec());
}

image read_image(const std::string& path, image_file_info* info) {
    auto input = open_checked(path);
    const OIIO::ImageSpec& spec = input->spec();
    image result(spec.width, spec.height, spec.nchannels);
    auto decode_failed = [&] {
        std::string why = input->geterror();
        return error(path, "cannot decode image (" + (why.empty() ? "truncated or corrupt" : why) + ")");
    };
    // Read in the file's own type and convert here: OIIO 2.4 converting while it reads allocates a
    // 64 MB buffer per read whatever the image's size (66 ms for an 8x4 PFM under ASan, against
    // 0.07 ms native). Channels of different types are read converted.
    if (spec.channelformats.empty()) {
        std::vector<unsigned char> native(spec.image_bytes(true));
        if (!input->read_image(0, 0, 0, spec.nchannels, spec.format, native.data())) throw decode_failed();
        size_t row_values = size_t(spec.width) * size_t(spec.nchannels), row_bytes = spec.scanline_bytes(true);
        for (size_t y = 0; y < size_t(spec.height); ++y)  // by rows: a count is an int
            if (!OIIO::convert_pixel_values(spec.format, native.data() + y * row_bytes, OIIO::TypeDesc::FLOAT,
                                            result.data.data() + y * row_values, int(row_values)))
                throw decode_failed();
    } else if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, result.data.data())) {
        throw decode_failed();
    }
    if (info) *info = info_of(spec);
    return result;
}

std::optional<image> read_layer(const std::string& path, const std::string& name) {
    image_file_info info;
    image all = read_image(path, &info);
    const std::vector<std::string>& channels = info.channel_names;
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
