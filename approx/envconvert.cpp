#include "approx/envconvert.h"

#include <fmt/core.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/image.h"
#include "core/output_files.h"
#include "core/stopwatch.h"
#include "core/version.h"

namespace iblab {

namespace {

envmap empty_map(env_layout layout, int width, int height) {
    envmap env;
    env.layout = layout;
    env.width = width;
    env.height = height;
    env.texels.assign(size_t(width) * size_t(height) * (layout == env_layout::cube ? 6 : 1), vec3(0));
    return env;
}

std::array<double, 3> integral(const envmap& env) {
    std::array<double, 3> sum{};
    for (int t = 0; t < env.texel_count(); ++t)
        for (int c = 0; c < 3; ++c)
            sum[size_t(c)] += double(env.texels[size_t(t)][c]) * texel_solid_angle(env, t);
    return sum;
}

}  // namespace

envmap convert_envmap(const envmap& source, env_layout to, int width, int height) {
    envmap out = empty_map(to, width, height);
    out.file = source.file + " (converted to " + to_string(to) + ")";
    std::vector<double> flux(size_t(out.texel_count()) * 3, 0.0);
    std::vector<int> hits(size_t(out.texel_count()), 0);
    std::vector<std::pair<int, double>> points;  // target texel, share of the source texel
    for (int texel = 0; texel < source.texel_count(); ++texel) {
        vec3 L = source.texels[size_t(texel)];
        if (is_black(L)) continue;
        // sub-points half a target texel apart where this texel lands (so that none is
        // missed), each carrying the part of the texel's solid angle around it
        double omega = texel_solid_angle(source, texel);
        auto centre = texel_point_direction(source, texel, {0.5f, 0.5f});
        if (!centre) centre = texel_point_direction(source, texel, {0.25f, 0.25f});
        double target_omega =
            centre ? texel_solid_angle(out, texel_index(out, world_from_map(source, *centre))) : omega;
        int m = std::clamp(int(std::ceil(2 * std::sqrt(omega / target_omega))), 2, 64);
        points.clear();
        double total = 0;
        for (int j = 0; j < m; ++j)
            for (int i = 0; i < m; ++i) {
                auto d = texel_point_direction(source, texel,
                                               {(float(i) + 0.5f) / float(m), (float(j) + 0.5f) / float(m)});
                if (!d) continue;
                double share = texel_jacobian(source, texel, *d);
                points.emplace_back(texel_index(out, world_from_map(source, *d)), share);
                total += share;
            }
        for (auto [target, share] : points) {
            for (int c = 0; c < 3; ++c)
                flux[size_t(target) * 3 + size_t(c)] += double(L[c]) * omega * share / total;
            ++hits[size_t(target)];
        }
    }
    for (int t = 0; t < out.texel_count(); ++t) {
        vec3& texel = out.texels[size_t(t)];
        double omega = texel_solid_angle(out, t);
        if (hits[size_t(t)] > 0) {
            for (int c = 0; c < 3; ++c) texel[c] = float(flux[size_t(t) * 3 + size_t(c)] / omega);
        } else if (auto d = texel_point_direction(out, t, {0.5f, 0.5f})) {
            texel = env_radiance(source, *d);  // no source point landed here (or a black texel)
        }
    }
    return out;
}

envconvert_result run_envconvert(const envconvert_options& options) {
    envconvert_result r;
    r.options = options;
    envmap source = load_envmap(options.input, options.format);
    int width = options.width, height = options.height;
    if (width <= 0) {
        double texels = double(source.texel_count());
        switch (options.to) {
            case env_layout::latlong:  // exactly 2:1, so that the file's layout reads back as lat-long
                height = int(std::lround(std::sqrt(texels / 2))), width = 2 * height;
                break;
            case env_layout::cube: width = height = int(std::lround(std::sqrt(texels / 6))); break;
            case env_layout::angular:
                width = height = int(std::lround(std::sqrt(texels * 4 / double(pi))));
                break;
        }
    }
    if (options.to == env_layout::cube) height = width;
    if (width < 1 || height < 1 || size_t(width) * size_t(height) * 6 > max_env_texels)
        throw error("--size", fmt::format("{}x{} is out of range", width, height));

    auto start = stopwatch_clock::now();
    r.converted = convert_envmap(source, options.to, width, height);
    r.seconds = seconds_since(start);
    r.from = source.layout;
    r.integral_source = integral(source);
    r.integral_result = integral(r.converted);
    return r;
}

nlohmann::json to_json(const envconvert_result& r) {
    const envmap& out = r.converted;
    return {
        {"program", "iblab envconvert"},
        {"version", IBLAB_VERSION},
        {"input", r.options.input},
        {"from", to_string(r.from)},
        {"to", to_string(out.layout)},
        {"width", out.width},
        {"height", out.height},
        {"file_layout", out.layout == env_layout::cube ? "horizontal cross" : "single image"},
        {"integral_source", r.integral_source},
        {"integral_result", r.integral_result},
        {"seconds", r.seconds},
    };
}

void envconvert_command(const envconvert_options& options) {
    check_exr_output(options.output);
    check_outputs_apart({options.output, options.output + ".json"}, {options.input});
    envconvert_result r = run_envconvert(options);
    image pixels = envmap_image(r.converted);
    nlohmann::json info = to_json(r);
    write_outputs(
        {{options.output,
          [&](const std::string& p) {
              write_exr(p, {{"", &pixels}});
          }},
         {options.output + ".json", [&](const std::string& p) { write_text(p, info.dump(2) + "\n"); }}});
}

}  // namespace iblab
