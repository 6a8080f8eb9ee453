#include "core/output_files.h"

#include <fmt/core.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace iblab {

void write_outputs(const std::vector<output_file>& files) {
    namespace fs = std::filesystem;
    std::vector<std::string> temporaries;
    try {
        for (const output_file& f : files) {
            if (auto parent = fs::path(f.path).parent_path(); !parent.empty()) fs::create_directories(parent);
            temporaries.push_back(fmt::format("{}.tmp{}", f.path, getpid()));
            f.write(temporaries.back());
        }
        for (size_t i = 0; i < files.size(); ++i) fs::rename(temporaries[i], files[i].path);
    } catch (...) {
        std::error_code ignored;
        for (const std::string& tmp : temporaries) fs::remove(tmp, ignored);
        throw;
    }
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    if (!out.flush()) throw error(path, "cannot write");
}

void check_outputs_apart(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
    namespace fs = std::filesystem;
    for (const std::string& output : outputs)
        for (const std::string& input : inputs) {
            std::error_code ec;
            if (!output.empty() && !input.empty() && fs::equivalent(output, input, ec))
                throw error(output,
                            fmt::format("is also an input of this command{}: iblab does not write over what "
                                        "it reads (name another output)",
                                        input == output ? "" : " (" + input + ")"));
        }
}

void check_exr_output(const std::string& path) {
    if (std::filesystem::path(path).extension() != ".exr")
        throw error(path, "the output must be an .exr file");
}

}  // namespace iblab
