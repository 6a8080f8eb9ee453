// libFuzzer: a scene card (JSON) naming a good glTF and map. Bad input must throw iblab::error.
#include "core/error.h"
#include "fuzz/fuzz_input.h"
#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    iblab::scene_request request;
    request.path = iblab::fuzz::write_input(data, size, "card.json");
    try {
        iblab::load_scene(request);
    } catch (const iblab::error&) {
    }
    return 0;
}
