#include "core/image.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfTileDescriptionAttribute.h>
#include <fmt/core.h>
#include <openexr.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "core/error.h"
#include "core/memory_limit.h"
#include "core/openimageio_module.h"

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

bool starts_as_exr(const std::string& path) {
    char magic[4] = {};
    std::ifstream file(path, std::ios::binary);
    return file.read(magic, 4) && std::memcmp(magic, "\x76\x2f\x31\x01", 4) == 0;
}

void check_is_file(const std::string& path) {
    if (std::error_code ec; !std::filesystem::is_regular_file(path, ec))
        throw error(path, std::filesystem::exists(path, ec) ? "not a file" : "no such file");
}

// --- OpenEXR -------------------------------------------------------------------------------------

// An EXR part's channels in the order OpenImageIO presents them (and iblab always has): by layer
// (the name up to its last dot, the beauty's empty layer first), within a layer R, G, B, Y, A, Z
// and their long names first, then the rest by name. The file stores them by name (B, G, R).
std::vector<std::string> channels_in_order(const Imf::ChannelList& list) {
    static constexpr std::array special = {"R",    "Red",  "G",  "Green", "B",     "Blue", "Y",
                                           "real", "imag", "A",  "Alpha", "AR",    "RA",   "AG",
                                           "GA",   "AB",   "BA", "Z",     "Depth", "Zback"};
    struct channel {
        std::string name, layer, suffix;
        size_t rank;
    };
    std::vector<channel> channels;
    for (auto it = list.begin(); it != list.end(); ++it) {
        channel c{it.name(), "", it.name(), special.size()};
        if (size_t dot = c.name.find_last_of('.'); dot != std::string::npos)
            c.layer = c.name.substr(0, dot + 1), c.suffix = c.name.substr(dot + 1);
        for (size_t i = 0; i < special.size(); ++i)
            if (strcasecmp(c.suffix.c_str(), special[i]) == 0) {
                c.rank = i;
                break;
            }
        channels.push_back(std::move(c));
    }
    std::sort(channels.begin(), channels.end(), [](const channel& a, const channel& b) {
        return std::tie(a.layer, a.rank, a.suffix) < std::tie(b.layer, b.rank, b.suffix);
    });
    std::vector<std::string> names;
    for (const channel& c : channels) names.push_back(c.name);
    return names;
}

image_file_info exr_info(const Imf::Header& header) {
    image_file_info info;
    info.channel_names = channels_in_order(header.channels());
    info.colour_space = "Linear";  // OpenEXR's convention, as OpenImageIO names it
    bool all_half = true, all_uint = true;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
        all_half &= it.channel().type == Imf::HALF, all_uint &= it.channel().type == Imf::UINT;
    info.bits_per_sample = all_half ? 16 : 32;
    info.floating_point = !all_uint;
    return info;
}

// f(), with what OpenEXR's C++ library says of a file it cannot read (its exception's words)
// after `doing`.
template <class F>
auto exr_call(const std::string& path, const char* doing, F&& f) {
    try {
        return f();
    } catch (const error&) {
        throw;
    } catch (const std::exception& e) {
        throw error(path, std::string(doing) + e.what() + ")");
    }
}

void check_exr_channels(const std::string& path, const Imf::Header& header) {
    if (header.hasType() && header.type().find("deep") != std::string::npos)
        throw error(path, "cannot read image (a deep OpenEXR image, not one of pixels)");
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
        if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
            throw error(path, fmt::format("cannot read image (Subsampled channels are not supported (channel "
                                          "\"{}\" has sampling {},{}).)",
                                          it.name(), it.channel().xSampling, it.channel().ySampling));
}

// A file that starts as an EXR, its header checked (check_exr_header, before OpenEXR's C++ library
// allocates what it declares) and open at its first part.
std::unique_ptr<Imf::InputFile> open_exr(const std::string& path) {
    check_exr_header(path);
    auto file = exr_call(path, "cannot read image (OpenEXR exception: ", [&] {
        return std::make_unique<Imf::InputFile>(path.c_str());
    });
    check_exr_channels(path, file->header());
    return file;
}

// The first part of an EXR file (as OpenImageIO reads it): its data window, every channel as
// float, in channels_in_order. Integer (UINT) channels are mapped to [0, 1].
image read_exr(const std::string& path, image_file_info* info) {
    std::unique_ptr<Imf::InputFile> file = open_exr(path);  // every part held to the memory limit
    const Imf::Header& header = file->header();
    const Imath::Box2i window = header.dataWindow();
    image result;
    result.width = window.max.x - window.min.x + 1, result.height = window.max.y - window.min.y + 1;
    const std::vector<std::string> names = channels_in_order(header.channels());
    result.channels = int(names.size());
    if (result.width <= 0 || result.height <= 0 || result.channels <= 0)
        throw error(path, "image has no pixels");
    std::vector<bool> integer(names.size());
    for (size_t c = 0; c < names.size(); ++c)
        integer[c] = header.channels().find(names[c]).channel().type == Imf::UINT;
    const bool any_uint = std::find(integer.begin(), integer.end(), true) != integer.end();
    // Read in bands of about 1 MB (whole rows of tiles) into an image with room for 16 floats a
    // byte of the file (maps hold 1 to 4) that grows past that as it is read: a file that declares
    // more pixels than it holds fails before they are allocated.
    const size_t row_values = size_t(result.width) * size_t(result.channels);
    int band = int(std::clamp<size_t>((size_t(1) << 18) / row_values, 1, size_t(result.height)));
    if (header.hasTileDescription()) {
        int tile = int(header.tileDescription().ySize);
        band = std::max(1, band / tile) * tile;
    }
    std::error_code ec;
    size_t file_floats = 16 * size_t(std::filesystem::file_size(path, ec));
    result.data.reserve(
        std::min(row_values * size_t(result.height), std::max(file_floats, size_t(band) * row_values)));
    std::vector<uint32_t> integers(any_uint ? size_t(band) * row_values : 0);
    const size_t pixel_bytes = sizeof(float) * size_t(result.channels),
                 row_bytes = pixel_bytes * result.width;
    for (int y = 0; y < result.height; y += band) {
        int rows = std::min(band, result.height - y), y0 = window.min.y + y;
        size_t at = result.data.size();
        result.data.resize(at + size_t(rows) * row_values);
        Imf::FrameBuffer frame;
        for (size_t c = 0; c < names.size(); ++c) {
            char* base = integer[c] ? reinterpret_cast<char*>(integers.data() + c)
                                    : reinterpret_cast<char*>(result.data.data() + at + c);
            frame.insert(names[c], Imf::Slice::Make(integer[c] ? Imf::UINT : Imf::FLOAT, base,
                                                    Imath::V2i(window.min.x, y0), result.width, rows,
                                                    pixel_bytes, row_bytes));
        }
        exr_call(path, "cannot decode image (Failed OpenEXR read: ", [&] {
            file->setFrameBuffer(frame);
            file->readPixels(y0, y0 + rows - 1);
        });
        if (any_uint)
            for (size_t c = 0; c < names.size(); ++c)
                if (integer[c])
                    for (size_t v = c; v < size_t(rows) * row_values; v += size_t(result.channels))
                        result.data[at + v] = float(double(integers[v]) / 4294967295.0);
    }
    result.data.shrink_to_fit();  // the image outgrew its room
    if (info) *info = exr_info(header);
    return result;
}

// --- through OpenImageIO's module ----------------------------------------------------------------

// Opens a file of another format and checks what its header declares before anything is allocated.
std::unique_ptr<openimageio::image_file> open_other_format(const std::string& path) {
    std::unique_ptr<openimageio::image_file> file = openimageio::module().open(path);
    const openimageio::file_header& h = file->header();
    if (h.width <= 0 || h.height <= 0 || h.channels <= 0) throw error(path, "image has no pixels");
    if (h.depth > 1) throw error(path, fmt::format("is a volume ({} slices), not an image", h.depth));
    check_image_memory(path, h.width, h.height, h.channels, 0);
    // an uncompressed format holds every pixel in the file (at least a bit a channel: PBM); a
    // header that declares more is refused before allocating (a 48-byte PFM declaring 8000x4000
    // took 20 s and 400 MB to fail under ASan)
    std::error_code ec;
    double file_bits = double(std::filesystem::file_size(path, ec)) * 8;
    if (h.format == "pnm" && !ec && file_bits < double(h.width) * double(h.height) * double(h.channels))
        throw error(path, fmt::format("the file is too short for the {}x{} pixels its header declares",
                                      h.width, h.height));
    return file;
}

}  // namespace

image_file_info read_image_info(const std::string& path) {
    check_is_file(path);
    if (starts_as_exr(path)) return exr_info(open_exr(path)->header());
    return open_other_format(path)->header().info;
}

image read_image(const std::string& path, image_file_info* info) {
    check_is_file(path);
    if (starts_as_exr(path)) return read_exr(path, info);
    std::unique_ptr<openimageio::image_file> file = open_other_format(path);
    image result = file->read_pixels();
    if (info) *info = file->header().info;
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
    const int width = layers[0].pixels->width, height = layers[0].pixels->height;
    try {
        Imf::Header header(width, height);
        header.compression() = Imf::ZIP_COMPRESSION;
        Imf::FrameBuffer frame;
        for (const image_layer& layer : layers) {
            const image& pixels = *layer.pixels;
            IBLAB_CHECK(pixels.width == width && pixels.height == height);
            IBLAB_CHECK(pixels.channels == 1 || pixels.channels == 3);
            std::string prefix = layer.name.empty() ? "" : layer.name + ".";
            std::vector<std::string> names{prefix + "Y"};
            if (pixels.channels == 3) names = {prefix + "R", prefix + "G", prefix + "B"};
            const size_t pixel_bytes = sizeof(float) * size_t(pixels.channels);
            for (size_t c = 0; c < names.size(); ++c) {
                header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
                frame.insert(names[c], Imf::Slice(Imf::FLOAT, (char*)(pixels.data.data() + c), pixel_bytes,
                                                  pixel_bytes * size_t(width)));
            }
        }
        Imf::OutputFile file(path.c_str(), header);
        file.setFrameBuffer(frame);
        file.writePixels(height);
    } catch (const std::exception& e) {
        throw error(path, std::string("cannot write EXR (") + e.what() + ")");
    }
}

namespace {

// libpng reports an error by calling this, which returns to the setjmp in write_png with the
// message kept in its error pointer (a std::string).
[[noreturn]] void png_failed(png_structp png, png_const_charp message) {
    *static_cast<std::string*>(png_get_error_ptr(png)) = message ? message : "unknown error";
    png_longjmp(png, 1);
}

}  // namespace

void write_png(const std::string& path, const image& rgb, const std::string& description) {
    IBLAB_CHECK(rgb.channels == 3);
    // float to 8 bits as OpenImageIO converts: v * 255 rounded half away from zero, clamped
    std::vector<png_byte> bytes(rgb.data.size());
    for (size_t i = 0; i < bytes.size(); ++i) {
        float s = rgb.data[i] * 255.0f;
        s += s < 0 ? -0.5f : 0.5f;
        bytes[i] = png_byte(std::clamp(s, 0.0f, 255.0f));
    }
    std::vector<png_bytep> rows(size_t(rgb.height));
    for (size_t y = 0; y < rows.size(); ++y) rows[y] = bytes.data() + y * size_t(rgb.width) * 3;
    std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "wb"), std::fclose);
    if (!file) throw error(path, std::string("cannot write PNG (") + std::strerror(errno) + ")");
    std::string why;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &why, png_failed, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    png_text text{};
    text.compression = PNG_TEXT_COMPRESSION_NONE;
    text.key = const_cast<char*>("Description");
    text.text = const_cast<char*>(description.c_str());
    // nothing below the setjmp has a destructor: libpng's error returns here by longjmp
    volatile bool written = false;
    if (png && info && setjmp(png_jmpbuf(png)) == 0) {
        png_init_io(png, file.get());
        png_set_IHDR(png, info, png_uint_32(rgb.width), png_uint_32(rgb.height), 8, PNG_COLOR_TYPE_RGB,
                     PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
        png_set_text(png, info, &text, 1);
        png_write_info(png, info);
        png_write_image(png, rows.data());
        png_write_end(png, nullptr);
        written = true;
    }
    if (!png || !info) why = "out of memory";
    png_destroy_write_struct(&png, &info);
    if (std::fclose(file.release()) != 0 && why.empty()) why = std::strerror(errno);
    if (!written || !why.empty()) throw error(path, "cannot write PNG (" + why + ")");
}

}  // namespace iblab
