#include "renderer/merge_command.h"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "core/version.h"
#include "renderer/render_command.h"
#include "renderer/render_state.h"

namespace iblab {

namespace {

std::string state_file(const std::string& part) {
    return std::filesystem::path(part).extension() == ".state" ? part : part + ".state";
}

}  // namespace

merge_result run_merge(const merge_options& options) {
    if (options.parts.empty()) throw error("merge", "no parts to merge");
    struct part {
        std::string file;
        render_state state;
        nlohmann::json identity;
    };
    std::vector<part> parts;
    for (const std::string& file : options.parts) {
        render_state state = read_render_state(state_file(file));
        nlohmann::json identity = nlohmann::json::parse(state.identity, nullptr, false);
        if (!identity.is_object() || !identity.contains("spp"))
            throw error(file, "is not a partial render (its state names no render)");
        parts.push_back({file, std::move(state), std::move(identity)});
    }
    for (const part& p : parts)
        if (std::string key = identity_difference(parts[0].identity, p.identity); !key.empty())
            throw error(p.file, fmt::format("does not belong with {}: its '{}' is {}, not {}", parts[0].file,
                                            key, p.identity.value(key, nlohmann::json()).dump(),
                                            parts[0].identity.value(key, nlohmann::json()).dump()));
    std::stable_sort(parts.begin(), parts.end(), [](const part& a, const part& b) {
        return a.state.first_sample < b.state.first_sample;
    });
    const uint32_t spp = parts[0].identity["spp"].get<uint32_t>();
    uint32_t next = 0;
    const part* previous = nullptr;
    for (const part& p : parts) {
        uint32_t begin = p.state.first_sample, end = begin + p.state.samples;
        if (begin < next)
            throw error(p.file, fmt::format("samples {}..{} overlap those of {} (..{})", begin, end - 1,
                                            previous->file, next - 1));
        if (begin > next)
            throw error(p.file, fmt::format("samples {}..{} are missing (before this part's {}..{})", next,
                                            begin - 1, begin, end - 1));
        next = end;
        previous = &p;
    }
    if (next != spp)
        throw error(previous->file, fmt::format("samples {}..{} of the {} are missing (after this part)",
                                                next, spp - 1, spp));

    merge_result result;
    result.identity = parts[0].identity;
    render_state all = empty_render_state(parts[0].state.width, parts[0].state.height, parts[0].state.aovs);
    for (const part& p : parts) {
        append_samples(all, p.state);
        result.parts.push_back({p.file, {p.state.first_sample, p.state.first_sample + p.state.samples}});
    }
    all.identity = parts[0].state.identity;
    result.render = result_from_state(std::move(all));
    return result;
}

nlohmann::json to_json(const merge_result& r) {
    nlohmann::json parts = nlohmann::json::array();
    for (const auto& [file, range] : r.parts)
        parts.push_back({{"file", file}, {"sample_range", {range.first, range.second}}});
    return {{"program", "iblab merge"}, {"version", IBLAB_VERSION},
            {"identity", r.identity},   {"parts", parts},
            {"spp", r.render.spp},      {"seconds", r.render.seconds},
            {"rays", r.render.rays},    {"nonfinite_samples", r.render.nonfinite_samples}};
}

void merge_command(const merge_options& options) {
    if (std::filesystem::path(options.output).extension() != ".exr")
        throw error(options.output, "the output must be an .exr file");
    check_outputs_apart({options.output, options.output + ".json", options.output + ".state"}, options.parts);
    merge_result result = run_merge(options);
    std::vector<output_file> files = render_outputs(options.output, result.render, to_json(result));
    files.push_back({options.output + ".state",
                     [&](const std::string& p) { write_render_state(p, result.render.state); }});
    write_outputs(files);
}

}  // namespace iblab
