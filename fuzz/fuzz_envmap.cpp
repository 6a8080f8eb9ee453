// libFuzzer: an environment map file (PFM or OpenEXR, by its first bytes) in one of the layouts,
// chosen by the input's length (mutations change it, so every layout meets every kind of file).
// Bad input must throw iblab::error.
#include <array>
#include <cstring>

#include "core/error.h"
#include "fuzz/fuzz_input.h"
#include "scene/envmap.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static constexpr std::array formats = {"auto", "latlong", "cube", "angular"};
    bool pfm = size >= 2 && std::memcmp(data, "PF", 2) == 0;
    std::string path = iblab::fuzz::write_input(data, size, pfm ? "map.pfm" : "map.exr");
    try {
        iblab::load_envmap(path, formats[size % formats.size()]);
    } catch (const iblab::error&) {
    }
    return 0;
}
