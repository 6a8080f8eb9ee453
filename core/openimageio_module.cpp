// libiblab_openimageio.so: the one file that touches OpenImageIO (see openimageio_module.h). It
// links nothing of iblab's: its errors are iblab::error (a header-only type), its checks against
// the machine's memory are made by the caller between open and read_pixels.
#include "core/openimageio_module.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>

#include "core/error.h"

namespace iblab::openimageio {

namespace {

// The formats iblab reads through OpenImageIO (its names): maps in Radiance HDR and PFM, and the
// display-referred images compare takes (OpenEXR is read by iblab_core). The one the file's
// extension names is tried first, the others by their first bytes; OpenImageIO left to itself
// tries each of its dozens of readers (a corrupt .exr tried as a camera raw, a WebP, a DICOM ...
// took most of a bad map's time).
constexpr std::array image_formats = {"hdr", "pnm", "png", "jpeg", "tiff", "bmp"};
constexpr const char* image_formats_text = "OpenEXR, Radiance HDR, PFM or PNM, PNG, JPEG, TIFF, BMP";

std::unique_ptr<OIIO::ImageInput> open_known_format(const std::string& path) {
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

file_header header_of(const OIIO::ImageInput& input) {
    const OIIO::ImageSpec& spec = input.spec();
    file_header h;
    h.width = spec.width, h.height = spec.height, h.channels = spec.nchannels, h.depth = spec.depth;
    h.format = input.format_name();
    h.info.channel_names = spec.channelnames;
    h.info.colour_space = spec.get_string_attribute("oiio:ColorSpace");
    h.info.bits_per_sample = spec.get_int_attribute("oiio:BitsPerSample", int(spec.format.size()) * 8);
    auto base = OIIO::TypeDesc::BASETYPE(spec.format.basetype);
    h.info.floating_point =
        base == OIIO::TypeDesc::FLOAT || base == OIIO::TypeDesc::HALF || base == OIIO::TypeDesc::DOUBLE;
    return h;
}

class oiio_file final : public image_file {
  public:
    oiio_file(const std::string& path)
        : path_(path), input_(open_known_format(path)), header_(header_of(*input_)) {}
    const file_header& header() const override { return header_; }
    image read_pixels() override;

  private:
    std::string path_;
    std::unique_ptr<OIIO::ImageInput> input_;
    file_header header_;
};

image oiio_file::read_pixels() {
    const OIIO::ImageSpec& spec = input_->spec();
    auto decode_failed = [&] {
        std::string why = input_->geterror();
        return error(path_, "cannot decode image (" + (why.empty() ? "truncated or corrupt" : why) + ")");
    };
    image result;
    result.width = spec.width, result.height = spec.height, result.channels = spec.nchannels;
    const size_t row_values = size_t(spec.width) * size_t(spec.nchannels);
    if (!spec.channelformats.empty()) {  // channels of different types: OpenImageIO converts
        result.data.resize(row_values * size_t(spec.height));
        if (!input_->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, result.data.data()))
            throw decode_failed();
        return result;
    }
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
    size_t file_floats = 16 * size_t(std::filesystem::file_size(path_, ec));
    result.data.reserve(
        std::min(row_values * size_t(spec.height), std::max(file_floats, size_t(band) * row_values)));
    for (int y = 0; y < spec.height; y += band) {
        int rows = std::min(band, spec.height - y), y0 = spec.y + y;
        bool read =
            spec.tile_width > 0
                ? input_->read_tiles(0, 0, spec.x, spec.x + spec.width, y0, y0 + rows, spec.z, spec.z + 1, 0,
                                     spec.nchannels, OIIO::TypeDesc::UNKNOWN, native.get())
                : input_->read_scanlines(0, 0, y0, y0 + rows, spec.z, 0, spec.nchannels,
                                         OIIO::TypeDesc::UNKNOWN, native.get());
        if (!read) throw decode_failed();
        size_t at = result.data.size();
        result.data.resize(at + size_t(rows) * row_values);
        for (size_t r = 0; r < size_t(rows); ++r)  // by rows: a count is an int
            if (!OIIO::convert_pixel_values(spec.format, native.get() + r * row_bytes, OIIO::TypeDesc::FLOAT,
                                            result.data.data() + at + r * row_values, int(row_values)))
                throw decode_failed();
    }
    result.data.shrink_to_fit();  // the image outgrew its room
    return result;
}

OIIO::ImageBuf wrap(const image& img) {
    OIIO::ImageBuf buf(OIIO::ImageSpec(img.width, img.height, img.channels, OIIO::TypeDesc::FLOAT));
    buf.set_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, img.data.data());
    return buf;
}

image unwrap(const OIIO::ImageBuf& buf) {
    image out(buf.spec().width, buf.spec().height, buf.spec().nchannels);
    buf.get_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, out.data.data());
    return out;
}

std::unique_ptr<image_file> open(const std::string& path) {
    return std::make_unique<oiio_file>(path);
}

image colour_map(const image& unit, const std::string& map) {
    OIIO::ImageBuf rgb = OIIO::ImageBufAlgo::color_map(wrap(unit), 0, map);
    if (rgb.has_error()) throw error("", "cannot colour-map (" + rgb.geterror() + ")");
    return unwrap(rgb);
}

void draw_text(image& rgb, int x, int y, const std::string& text, int size, const std::string& font,
               const float (&colour)[3]) {
    OIIO::ImageBuf buf = wrap(rgb);
    if (!OIIO::ImageBufAlgo::render_text(buf, x, y, text, size, font, colour))
        throw error("", fmt::format("cannot draw the text '{}' ({}; font {})", text, buf.geterror(), font));
    rgb = unwrap(buf);
}

constexpr module_functions functions{open, colour_map, draw_text};

}  // namespace

}  // namespace iblab::openimageio

extern "C" const iblab::openimageio::module_functions* iblab_openimageio_module() {
    return &iblab::openimageio::functions;
}
