// Opening libiblab_openimageio.so on first use (see openimageio_module.h).
#include <dlfcn.h>

#include <filesystem>
#include <mutex>

#include "core/error.h"
#include "core/openimageio_module.h"
#include "core/process.h"

namespace iblab::openimageio {

namespace {

constexpr const char* module_file = "libiblab_openimageio.so";

const module_functions* open_module() {
    namespace fs = std::filesystem;
    // beside the executable (iblab), else where the build put it (the tests and benchmarks)
    std::vector<std::string> places{(fs::path(this_executable()).parent_path() / module_file).string(),
                                    IBLAB_OPENIMAGEIO_MODULE};
    std::string why;
    for (const std::string& place : places) {
        std::error_code ec;
        if (!fs::exists(place, ec)) continue;
        void* handle = dlopen(place.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* message = dlerror();
            why = message ? message : "dlopen failed";
            continue;
        }
        auto entry =
            reinterpret_cast<const module_functions* (*)()>(dlsym(handle, "iblab_openimageio_module"));
        if (entry) return entry();
        why = place + " has no iblab_openimageio_module";
    }
    throw error(module_file, "cannot open OpenImageIO's module, which reads images other than EXR (" +
                                 (why.empty() ? "not beside the executable nor at " + places[1] : why) +
                                 "): rebuild with `make build`");
}

}  // namespace

const module_functions& module() {
    static std::once_flag once;
    static const module_functions* functions = nullptr;
    std::call_once(once, [] { functions = open_module(); });
    return *functions;
}

}  // namespace iblab::openimageio
