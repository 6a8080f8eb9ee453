// What iblab takes from OpenImageIO, in a module of its own (libiblab_openimageio.so, built from
// openimageio_module.cpp) that is opened on first use. Linking Debian's OpenImageIO loads some 260
// shared libraries (OpenCV, FFmpeg, GDAL ...): 0.4 s and 130 MB before main, which every command
// paid. OpenEXR reads and writes EXR and libpng writes PNG in iblab_core itself; a command opens
// this module only for the other formats (Radiance HDR, PFM, PNG, JPEG, TIFF, BMP read) and for
// compare's colour maps and labels.
#pragma once

#include <memory>
#include <string>

#include "core/image.h"

namespace iblab::openimageio {

/// A file's header as OpenImageIO reads it.
struct file_header {
    int width = 0, height = 0, channels = 0, depth = 1;
    std::string format;  // OpenImageIO's name: "hdr", "pnm", "png" ...
    image_file_info info;
};

/// An image file opened by OpenImageIO: its header, then its pixels as float (integers mapped to
/// [0, 1], no colour conversion).
class image_file {
  public:
    virtual ~image_file() = default;
    virtual const file_header& header() const = 0;
    /// Throws iblab::error naming the file where its pixels cannot be decoded.
    virtual image read_pixels() = 0;
};

/// The module's functions. Each throws iblab::error naming the file or the problem.
struct module_functions {
    /// Opens any non-EXR format iblab reads, found by its extension first, then by its first bytes.
    std::unique_ptr<image_file> (*open)(const std::string& path);
    /// A one-channel image of values in [0, 1] through OpenImageIO's colour map ("inferno" ...).
    image (*colour_map)(const image& unit, const std::string& map);
    /// Draws `text` into an RGB image with its baseline's left end at (x, y), in `font` (a TrueType
    /// file) at `size` pixels.
    void (*draw_text)(image& rgb, int x, int y, const std::string& text, int size, const std::string& font,
                      const float (&colour)[3]);
};

/// The module, opened on the first call (from beside the running executable, else where the
/// build put it). Throws iblab::error if it cannot be opened.
const module_functions& module();

}  // namespace iblab::openimageio

/// The module's one exported symbol.
extern "C" const iblab::openimageio::module_functions* iblab_openimageio_module();
