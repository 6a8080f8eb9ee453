#include "renderer/render_state.h"

#include <fmt/core.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "renderer/render.h"

namespace iblab {

namespace {

constexpr const char* magic = "iblab render state 1";

size_t layer_size(int width, int height, aov_kind kind) {
    return kind == aov_kind::variance ? 0 : size_t(width) * size_t(height) * size_t(aov_channels(kind));
}

}  // namespace

render_state empty_render_state(int width, int height, const std::vector<aov_kind>& aovs) {
    render_state s;
    s.width = width;
    s.height = height;
    s.aovs = aovs;
    size_t pixels = size_t(width) * size_t(height);
    s.mean.assign(pixels * 3, 0.0);
    s.m2.assign(pixels * 3, 0.0);
    for (aov_kind k : aovs) s.layer_sums.emplace_back(layer_size(width, height, k), 0.0);
    return s;
}

void append_samples(render_state& a, const render_state& b) {
    IBLAB_CHECK(a.width == b.width && a.height == b.height && a.aovs == b.aovs &&
                b.first_sample == a.first_sample + a.samples);
    if (b.samples == 0) return;
    if (a.samples == 0) {
        uint32_t first = a.first_sample;
        a = b;
        a.first_sample = first;
        return;
    }
    // Chan, Golub and LeVeque (1979): the mean and M2 of two sets from theirs
    const double na = a.samples, nb = b.samples, n = na + nb;
    for (size_t i = 0; i < a.mean.size(); ++i) {
        double delta = b.mean[i] - a.mean[i];
        a.mean[i] += delta * (nb / n);
        a.m2[i] += b.m2[i] + delta * delta * (na * nb / n);
    }
    for (size_t l = 0; l < a.aovs.size(); ++l) {
        bool id = a.aovs[l] == aov_kind::mesh_id || a.aovs[l] == aov_kind::material_id;
        std::vector<double>& sums = a.layer_sums[l];
        const std::vector<double>& more = b.layer_sums[l];
        for (size_t i = 0; i < sums.size(); ++i)
            sums[i] = id ? (sums[i] == more[i] ? sums[i] : double(id_mixed)) : sums[i] + more[i];
    }
    a.samples += b.samples;
    a.rays += b.rays;
    a.nonfinite_samples += b.nonfinite_samples;
    a.seconds += b.seconds;
}

void write_render_state(const std::string& path, const render_state& s) {
    nlohmann::json aovs = nlohmann::json::array();
    for (aov_kind k : s.aovs) aovs.push_back(to_string(k));
    nlohmann::json header = {{"width", s.width},
                             {"height", s.height},
                             {"aovs", aovs},
                             {"first_sample", s.first_sample},
                             {"samples", s.samples},
                             {"rays", s.rays},
                             {"nonfinite_samples", s.nonfinite_samples},
                             {"seconds", s.seconds},
                             {"identity", nlohmann::json::parse(s.identity.empty() ? "{}" : s.identity)}};
    std::ofstream out(path, std::ios::binary);
    out << magic << "\n" << header.dump() << "\n";
    auto put = [&](const std::vector<double>& v) {
        out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
    };
    put(s.mean);
    put(s.m2);
    for (const auto& sums : s.layer_sums) put(sums);
    if (!out.flush()) throw error(path, "cannot write the render state");
}

render_state read_render_state(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw error(path, "cannot read the render state (no such file?)");
    std::string first, line;
    if (!std::getline(in, first) || first != magic) throw error(path, "not an iblab render state");
    if (!std::getline(in, line)) throw error(path, "the render state is truncated");
    nlohmann::json h = nlohmann::json::parse(line, nullptr, false);
    render_state s;
    try {
        s.width = h.at("width").get<int>();
        s.height = h.at("height").get<int>();
        for (const auto& name : h.at("aovs")) s.aovs.push_back(parse_aovs(name.get<std::string>()).at(0));
        s.first_sample = h.at("first_sample").get<uint32_t>();
        s.samples = h.at("samples").get<uint32_t>();
        s.rays = h.at("rays").get<uint64_t>();
        s.nonfinite_samples = h.at("nonfinite_samples").get<uint64_t>();
        s.seconds = h.at("seconds").get<double>();
        s.identity = h.at("identity").dump();
    } catch (const std::exception&) {
        throw error(path, "the render state's header is damaged");
    }
    if (s.width <= 0 || s.height <= 0 || s.width > 16384 || s.height > 16384)
        throw error(path, "the render state's film size is out of range");
    render_state sized = empty_render_state(s.width, s.height, s.aovs);
    auto get = [&](std::vector<double>& v) {
        in.read(reinterpret_cast<char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
        if (size_t(in.gcount()) != v.size() * sizeof(double))
            throw error(path, "the render state is truncated");
    };
    s.mean = std::move(sized.mean);
    s.m2 = std::move(sized.m2);
    s.layer_sums = std::move(sized.layer_sums);
    get(s.mean);
    get(s.m2);
    for (auto& sums : s.layer_sums) get(sums);
    if (in.peek() != std::char_traits<char>::eof()) throw error(path, "the render state has trailing bytes");
    for (double v : s.mean)
        if (!std::isfinite(v)) throw error(path, "the render state holds a non-finite value");
    return s;
}

}  // namespace iblab
