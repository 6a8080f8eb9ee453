#include "core/image.h"

#include <OpenImageIO/imageio.h>
#include <fmt/core.h>
#include <openexr.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "core/error.h"
#include "core/memory_limit.h"

namespace iblab {

namespace {

// Before allocating (a header can claim any size): the image's floats and the copy read into them,
// and `other_bytes` more.
void check_image_memory(const std::string& path, int64_t width, int64_t height, int channels,
                        double other_bytes) {
    check_memory(path, fmt::format("a {}x{} image of {} channels", width, height, channels),
                 double(width) * double(height) * channels * 4 * 2 + other_bytes);
}

// OpenEXR's C++ library allocates what a header declares before it checks it against the file: a
// 1.6 KB file whose string attribute claims 1.3 GB took 1.4 GB of memory to fail, and a data window
// of any size gets its line buffers and chunk table (the environment-map fuzzer's timeouts). Its
// core library reads every part's header checked against the file's size: a header it refuses
// (strictly) is refused here in its words, and so is a part larger than the memory limit or with
// more chunks than the file has room for (8 bytes each in its table).
void check_exr_header(const std::string& path) {
    {
        char magic[4] = {};
        std::ifstream file(path, std::ios::binary);
        if (!file.read(magic, 4) || std::memcmp(magic, "\x76\x2f\x31\x01", 4) != 0) return;
    }
    static thread_local std::string first_message;
    first_message.clear();
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.flags = EXR_CONTEXT_FLAG_STRICT_HEADER;
    init.error_handler_fn = [](exr_const_context_t, exr_result_t code, const char* message) {
        if (first_message.empty()) first_message = message ? message : exr_get_default_error_message(code);
    };
    exr_context_t context = nullptr;
    std::unique_ptr<exr_context_t, void (*)(exr_context_t*)> finish(&context,
                                                                    [](exr_context_t* c) { exr_finish(c); });
    if (exr_result_t result = exr_start_read(&context, path.c_str(), &init); result != EXR_ERR_SUCCESS)
        throw error(path, "its OpenEXR header is invalid (" +
                              (first_message.empty() ? std::string(exr_get_default_error_message(result))
                                                     : first_message) +
                              ")");
    std::error_code ec;
    double file_bytes = double(std::filesystem::file_size(path, ec));
    int parts = 0;
    exr_get_count(context, &parts);
    for (int part = 0; part < parts; ++part) {
        exr_attr_box2i_t window{};
        const exr_attr_chlist_t* channels = nullptr;
        int32_t chunks = 0;
        uint64_t chunk_bytes = 0;
        if (exr_get_data_window(context, part, &window) != EXR_ERR_SUCCESS ||
            exr_get_channels(context, part, &channels) != EXR_ERR_SUCCESS || !channels ||
            exr_get_chunk_count(context, part, &chunks) != EXR_ERR_SUCCESS ||
            exr_get_chunk_unpacked_size(context, part, &chunk_bytes) != EXR_ERR_SUCCESS)
            throw error(path, fmt::format("its OpenEXR header is invalid (part {})", part));
        int64_t width = int64_t(window.max.x) - window.min.x + 1,
                height = int64_t(window.max.y) - window.min.y + 1;
        check_image_memory(path, width, height, channels->num_channels,
                           4 * double(chunk_bytes));  // and the library's buffers, a few chunks
        if (!ec && double(chunks) * 8 > file_bytes)
            throw error(path,
                        fmt::format("the file is too short for the {} chunks its header declares", chunks));
    }
}

// The formats iblab reads (OpenImageIO's names): maps in OpenEXR, Radiance HDR and PFM, and the
// display-referred images compare takes. The one the file's extension names is tried first, the
// others by their first bytes; OpenImageIO left to itself tries each of its dozens of readers (a
// corrupt .exr tried as a camera raw, a WebP, a DICOM ... took most of a bad map's time).
constexpr std::array image_formats = {"openexr", "hdr", "pnm", "png", "jpeg", "tiff", "bmp"};
constexpr const char* image_formats_text = "OpenEXR, Radiance HDR, PFM or PNM, PNG, JPEG, TIFF, BMP";

std::unique_ptr<OIIO::ImageInput> open_known_format(const std::string& path) {
    if (std::error_code ec; !std::filesystem::is_regular_file(path, ec))
        throw error(path, std::filesystem::exists(path, ec) ? "not a file" : "no such file");
    std::string extension = std::filesystem::path(path).extension().string();
    if (!extension.empty()) extension.erase(0, 1);
    for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
    static const auto extensions = OIIO::get_extension_map();
    auto named = [&](const std::string& format) {
        auto it = extensions.find(format);
        return it != extensions.end() &&
               std::find(it->second.begin(), it->second.end(), extension) != it->second.end();
    };
    std::vector<std::string> order;
    for (const char* format : image_formats)
        if (named(format))
            order.insert(order.begin(), format);
        else
            order.push_back(format);
    for (const std::string& format : order) {
        std::unique_ptr<OIIO::ImageInput> input = OIIO::ImageInput::create(format, /*do_open=*/false);
        if (!input || !input->valid_file(path)) continue;
        OIIO::ImageSpec ignored;
        if (!input->open(path, ignored)) {
            std::string why = input->geterror();
            throw error(path, "cannot read image (" + (why.empty() ? "truncated or corrupt" : why) + ")");
        }
        return input;
    }
    throw error(path, fmt::format("cannot read image (its bytes are none of the formats iblab reads: {})",
                                  image_formats_text));
}

// Opens a file and checks what its header declares before anything is allocated for it.
std::unique_ptr<OIIO::ImageInput> open_checked(const std::string& path) {
    check_exr_header(path);
    std::unique_ptr<OIIO::ImageInput> input = open_known_format(path);
    const OIIO::ImageSpec& spec = input->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) throw error(path, "image has no pixels");
    if (spec.depth > 1) throw error(path, fmt::format("is a volume ({} slices), not an image", spec.depth));
    check_image_memory(path, spec.width, spec.height, spec.nchannels, 0);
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
    info.floating_point =
        base == OIIO::TypeDesc::FLOAT || base == OIIO::TypeDesc::HALF || base == OIIO::TypeDesc::DOUBLE;
    return info;
}

}  // namespace

image_file_info read_image_info(const std::string& path) {
    return info_of(open_checked(path)->spec());
}

image read_image(const std::string& path, image_file_info* info) {
    auto input = open_checked(path);
    const OIIO::ImageSpec& spec = input->spec();
    auto decode_failed = [&] {
        std::string why = input->geterror();
        return error(path, "cannot decode image (" + (why.empty() ? "truncated or corrupt" : why) + ")");
    };
    image result;
    result.width = spec.width, result.height = spec.height, result.channels = spec.nchannels;
    const size_t row_values = size_t(spec.width) * size_t(spec.nchannels);
    if (!spec.channelformats.empty()) {  // channels of different types: OpenImageIO converts
        result.data.resize(row_values * size_t(spec.height));
        if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, result.data.data()))
            throw decode_failed();
    } else {
        // Read as the file stores it (TypeDesc::UNKNOWN) and convert here: OIIO 2.4 given any type,
        // even the file's own, allocates 64 MB per read whatever the image's size (66 ms for an 8x4
        // PFM under ASan, against 0.07 ms). Read in bands of about 1 MB (whole rows of tiles) into an
        // image with room for 16 floats a byte of the file (maps hold 1 to 4) that grows past that as
        // it is read: a file that declares more pixels than it holds fails before they are allocated.
        const size_t row_bytes = spec.scanline_bytes(true);
        int band = int(std::clamp<size_t>((size_t(1) << 20) / row_bytes, 1, size_t(spec.height)));
        if (spec.tile_width > 0) band = std::max(1, band / spec.tile_height) * spec.tile_height;
        std::unique_ptr<unsigned char[]> native(new unsigned char[size_t(band) * row_bytes]);  // not cleared
        std::error_code ec;
        size_t file_floats = 16 * size_t(std::filesystem::file_size(path, ec));
        result.data.reserve(
            std::min(row_values * size_t(spec.height), std::max(file_floats, size_t(band) * row_values)));
        for (int y = 0; y < spec.height; y += band) {
            int rows = std::min(band, spec.height - y), y0 = spec.y + y;
            bool read =
                spec.tile_width > 0
                    ? input->read_tiles(0, 0, spec.x, spec.x + spec.width, y0, y0 + rows, spec.z, spec.z + 1,
                                        0, spec.nchannels, OIIO::TypeDesc::UNKNOWN, native.get())
                    : input->read_scanlines(0, 0, y0, y0 + rows, spec.z, 0, spec.nchannels,
                                            OIIO::TypeDesc::UNKNOWN, native.get());
            if (!read) throw decode_failed();
            size_t at = result.data.size();
            result.data.resize(at + size_t(rows) * row_values);
            for (size_t r = 0; r < size_t(rows); ++r)  // by rows: a count is an int
                if (!OIIO::convert_pixel_values(spec.format, native.get() + r * row_bytes,
                                                OIIO::TypeDesc::FLOAT,
                                                result.data.data() + at + r * row_values, int(row_values)))
                    throw decode_failed();
        }
        result.data.shrink_to_fit();  // the image outgrew its room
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
