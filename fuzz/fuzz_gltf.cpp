// libFuzzer: a .gltf or .glb (by its first bytes). Bad input must throw iblab::error.
#include <cstring>

#include "core/error.h"
#include "fuzz/fuzz_input.h"
#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    std::string path = iblab::fuzz::write_input(data, size, binary ? "scene.glb" : "scene.gltf");
    try {
        iblab::load_gltf(path);
    } catch (const iblab::error&) {
    }
    return 0;
}
