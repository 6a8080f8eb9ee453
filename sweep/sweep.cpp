#include "sweep/sweep.h"

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

#include "core/error.h"
#include "core/stopwatch.h"
#include "core/version.h"

namespace iblab {

sweep_result run_sweep(const sweep_options& options) {
    auto start = stopwatch_clock::now();
    sweep_result r;
    switch (options.kind) {
        case sweep_kind::fresnel: r = run_fresnel_sweep(options); break;
        case sweep_kind::sh_ringing: r = run_sh_ringing_sweep(options); break;
        case sweep_kind::ao_separation: r = run_ao_separation_sweep(options); break;
        case sweep_kind::refraction: r = run_refraction_sweep(options); break;
        case sweep_kind::parallax: r = run_parallax_sweep(options); break;
        case sweep_kind::tessellation: r = run_tessellation_sweep(options); break;
        case sweep_kind::sampling: r = run_sampling_sweep(options); break;
    }
    r.kind = options.kind;
    r.quick = options.quick;
    r.non_finite = count_non_finite(r) + int(r.dropped_samples);
    r.seconds = seconds_since(start);
    return r;
}

std::string default_sweep_env() {
    return std::string(IBLAB_SOURCE_DIR) + "/scenes/env/courtyard.exr";
}

std::optional<double> first_crossing(const std::vector<double>& x, const std::vector<double>& y,
                                     double threshold) {
    IBLAB_CHECK(x.size() == y.size());
    for (size_t i = 0; i < x.size(); ++i) {
        if (!(y[i] > threshold)) continue;
        if (i == 0) return x[0];
        double t = (threshold - y[i - 1]) / (y[i] - y[i - 1]);
        return x[i - 1] + t * (x[i] - x[i - 1]);
    }
    return std::nullopt;
}

std::vector<double> linear_grid(double a, double b, int n) {
    IBLAB_CHECK(n >= 2);
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(i + 1 == n ? b : a + (b - a) * i / (n - 1));
    return v;
}

std::vector<double> log_grid(double a, double b, int n) {
    std::vector<double> v = linear_grid(std::log10(a), std::log10(b), n);
    for (double& x : v) x = std::pow(10.0, x);
    v.front() = a;
    v.back() = b;
    return v;
}

vec3 direction_from_degrees(double elevation_deg, double azimuth_deg) {
    const double el = elevation_deg * std::numbers::pi / 180, az = azimuth_deg * std::numbers::pi / 180;
    return {float(std::cos(el) * std::cos(az)), float(std::sin(el)), float(std::cos(el) * std::sin(az))};
}

mesh icosphere(int level) {
    const float g = (1 + std::sqrt(5.0f)) / 2;  // the golden ratio: the icosahedron's corners
    mesh m;
    m.name = fmt::format("icosphere {}", level);
    for (vec3 p :
         {vec3{-1, g, 0}, vec3{1, g, 0}, vec3{-1, -g, 0}, vec3{1, -g, 0}, vec3{0, -1, g}, vec3{0, 1, g},
          vec3{0, -1, -g}, vec3{0, 1, -g}, vec3{g, 0, -1}, vec3{g, 0, 1}, vec3{-g, 0, -1}, vec3{-g, 0, 1}})
        m.positions.push_back(normalize(p));
    m.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                   {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                   {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int l = 0; l < level; ++l) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoint;
        auto middle = [&](uint32_t a, uint32_t b) {
            auto key = std::minmax(a, b);
            auto [it, added] = midpoint.try_emplace({key.first, key.second}, uint32_t(m.positions.size()));
            if (added) m.positions.push_back(normalize(m.positions[a] + m.positions[b]));
            return it->second;
        };
        std::vector<std::array<uint32_t, 3>> finer;
        for (auto [a, b, c] : m.triangles) {
            uint32_t ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
            finer.insert(finer.end(), {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}});
        }
        m.triangles = std::move(finer);
    }
    for (auto& t : m.triangles) {  // outward: the face normal along the face's centre
        vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
        if (dot(cross(b - a, c - a), a + b + c) < 0) std::swap(t[1], t[2]);
    }
    m.normals = m.positions;
    return m;
}

double mean_radiance(const envmap& map) {
    double sum = 0;
    for (int t = 0; t < map.texel_count(); ++t)
        sum += double(average(map.texels[size_t(t)])) * texel_solid_angle(map, t);
    return sum / (4 * std::numbers::pi);
}

sweep_env load_sweep_env(const sweep_options& options) {
    sweep_env e;
    e.path = options.env.empty() ? default_sweep_env() : options.env;
    e.file_name = std::filesystem::path(e.path).filename().string();
    e.map = load_envmap(e.path);
    e.map.rotation_deg = 0;
    e.sun_direction = direction_from_degrees(sweep_sun_elevation_deg, sweep_sun_azimuth_deg);
    e.sun = paint_sun(e.map, e.sun_direction, sweep_sun_radius_deg);
    return e;
}

painted_sun paint_sun(const envmap& map, vec3 direction, double radius_deg) {
    painted_sun p{map, map};
    const double cos_radius = std::cos(radius_deg * std::numbers::pi / 180);
    p.map_mean = mean_radiance(map);
    for (int t = 0; t < map.texel_count(); ++t) {
        std::optional<vec3> d = texel_point_direction(map, t, {0.5f, 0.5f});
        bool in_sun = d && double(dot(*d, direction)) >= cos_radius;
        p.sun_only.texels[size_t(t)] = vec3(in_sun ? 1.0f : 0.0f);
        if (!in_sun) continue;
        p.without_sun.texels[size_t(t)] = vec3(0.0f);
        p.solid_angle += texel_solid_angle(map, t);
        ++p.texels;
    }
    return p;
}

namespace {

int count_json(const nlohmann::json& j) {
    if (j.is_number_float()) return std::isfinite(j.get<double>()) ? 0 : 1;
    int n = 0;
    if (j.is_structured())
        for (const auto& item : j) n += count_json(item);
    return n;
}

}  // namespace

nlohmann::json to_json(const sweep_crossing& c) {
    nlohmann::json row = {{"method", c.method},
                          {"condition", c.condition},
                          {"metric", c.metric},
                          {"threshold", c.threshold},
                          {"first_exceeds_at", c.at ? nlohmann::json(*c.at) : nlohmann::json(nullptr)}};
    if (!c.at) row["first_exceeds_at_note"] = "never over the swept range";
    return row;
}

int count_non_finite(const sweep_result& r) {
    int n = count_json(r.details);
    for (const sweep_chart& c : r.charts) {
        for (double m : c.markers) n += std::isfinite(m) ? 0 : 1;
        for (const sweep_series& s : c.series) {
            for (double v : s.x) n += std::isfinite(v) ? 0 : 1;
            for (double v : s.y) n += std::isfinite(v) ? 0 : 1;
        }
    }
    for (const sweep_crossing& c : r.crossings) {
        n += std::isfinite(c.threshold) ? 0 : 1;
        if (c.at) n += std::isfinite(*c.at) ? 0 : 1;
    }
    return n;
}

std::string crossing_text(const std::optional<double>& at, const std::string& unit, int decimals) {
    if (!at) return "never";
    return fmt::format("past {:.{}f}{}{}", *at, decimals, unit.empty() ? "" : " ", unit);
}

series_peak peak(const sweep_series& s) {
    series_peak p{s.x.empty() ? 0 : s.x[0], -HUGE_VAL};
    for (size_t i = 0; i < s.y.size(); ++i)
        if (s.y[i] > p.y) p = {s.x[i], s.y[i]};
    if (s.y.empty()) p.y = 0;
    return p;
}

nlohmann::json to_json(const sweep_result& r) {
    nlohmann::json charts = nlohmann::json::array();
    for (const sweep_chart& c : r.charts) {
        nlohmann::json series = nlohmann::json::array();
        for (const sweep_series& s : c.series) series.push_back({{"label", s.label}, {"x", s.x}, {"y", s.y}});
        charts.push_back({{"name", c.name},
                          {"title", c.title},
                          {"xlabel", c.xlabel},
                          {"ylabel", c.ylabel},
                          {"log_x", c.log_x},
                          {"log_y", c.log_y},
                          {"markers", c.markers},
                          {"marker_label", c.marker_label},
                          {"series", series}});
    }
    nlohmann::json crossings = nlohmann::json::array();
    for (const sweep_crossing& c : r.crossings) crossings.push_back(to_json(c));
    return {{"sweep", to_string(r.kind)}, {"quick", r.quick},
            {"swept", r.swept},           {"charts", charts},
            {"crossings", crossings},     {"details", r.details},
            {"non_finite", r.non_finite}, {"dropped_samples", r.dropped_samples},
            {"summary", r.summary},       {"seconds", r.seconds},
            {"version", IBLAB_VERSION}};
}

}  // namespace iblab
