// What the fuzz targets share: the input written to a file in a scratch folder of the process
// (the loaders read files), beside copies of a good glTF and map for a scene card to name.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace iblab::fuzz {

// The process's scratch folder, removed when the fuzzer exits.
struct scratch_folder {
    std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("iblab_fuzz_" + std::to_string(getpid()));
    scratch_folder() {
        std::filesystem::create_directories(dir);
        for (const char* f : {"good_quad.gltf", "wide_8x4.pfm"})
            std::filesystem::copy_file(std::filesystem::path(IBLAB_BAD) / f, dir / f,
                                       std::filesystem::copy_options::overwrite_existing);
    }
    ~scratch_folder() {
        std::error_code ignored;
        std::filesystem::remove_all(dir, ignored);
    }
};

inline const std::filesystem::path& scratch() {
    static const scratch_folder folder;
    return folder.dir;
}

inline std::string write_input(const uint8_t* data, size_t size, const std::string& name) {
    std::string path = (scratch() / name).string();
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return path;
}

}  // namespace iblab::fuzz

// Inputs may declare images of any size: past 256 MiB they are refused (IBLAB_MEMORY_LIMIT_MB), so
// that the fuzzer's time goes to inputs rather than to clearing memory the sanitizer tracks.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
    setenv("IBLAB_MEMORY_LIMIT_MB", "256", 1);
    return 0;
}
