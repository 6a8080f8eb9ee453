#include "core/cpu_model.h"

#include <fmt/core.h>

#include <fstream>
#include <sstream>

namespace iblab {

namespace {

// The value of the first "key : value" line of the first processor's block.
std::string cpuinfo_field(const std::string& cpuinfo, const std::string& key) {
    std::istringstream in(cpuinfo);
    for (std::string line; std::getline(in, line);) {
        if (line.empty()) break;  // the end of the first processor's block
        size_t colon = line.find(':');
        if (colon == std::string::npos) continue;
        std::string name = line.substr(0, colon);
        name.erase(name.find_last_not_of(" \t") + 1);
        if (name != key) continue;
        size_t start = line.find_first_not_of(" \t", colon + 1);
        return start == std::string::npos ? std::string() : line.substr(start);
    }
    return {};
}

std::string widest_vector_extension() {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return "AVX-512";
    if (__builtin_cpu_supports("avx2")) return "AVX2";
    if (__builtin_cpu_supports("avx")) return "AVX";
    return "SSE2";
}

}  // namespace

std::string cpu_model(const std::string& cpuinfo, const std::string& vector_extension) {
    std::string name = cpuinfo_field(cpuinfo, "model name");
    std::string family = cpuinfo_field(cpuinfo, "cpu family"), model = cpuinfo_field(cpuinfo, "model");
    if (name.empty()) name = "unknown CPU";
    std::string numbers;
    if (!family.empty()) numbers = "family " + family + (model.empty() ? "" : " model " + model) + ", ";
    return fmt::format("{} ({}{})", name, numbers, vector_extension);
}

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::stringstream text;
    text << in.rdbuf();
    return cpu_model(text.str(), widest_vector_extension());
}

}  // namespace iblab
