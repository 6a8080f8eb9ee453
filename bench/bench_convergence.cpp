// How fast the `direct` integrator's error falls with the sample count (issue 13.3): direct
// lighting of the default scene and of a diffuse scene under a sun (the default scene's meshes,
// every material Lambertian, under scenes/env/sunset.exr, whose sun is about 6.5e3), relMSE over
// object pixels at 16, 64, 256 and 1024 spp (each the mean of 2048 / spp renders of their own
// seeds, and at least 8) against the project's own long reference, the fitted slope of log relMSE
// against log spp (-1 for independent samples; goal: steeper than -1.2) with its standard error
// from the spread of the renders' relMSEs at each level, and relMSE x seconds (lower is more
// efficient).
//
// The reference is two independent renders of REF_SPP / 2 each (other seeds), cached under the
// build folder; their mean is the reference, and their difference measures its own noise: the
// expected relMSE of a test against it is the test's own plus the reference's, relMSE(A, B) / 4,
// which is subtracted (the "corrected" column; the slope is fitted to it). Then the same slope
// over each mesh's pixels alone: which surfaces hold the scene's slope back.
// Environment: BENCH_CONVERGENCE_SIZE=WxH (default 128x96), BENCH_CONVERGENCE_REF_SPP (8192).
#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "bench/bench_common.h"
#include "core/stopwatch.h"
#include "renderer/render.h"

namespace {

using namespace iblab;

constexpr double relmse_epsilon = 0.01;  // compare's: mean (t - r)^2 / (r^2 + 0.01)
constexpr int samples_per_level = 2048;  // each level: 2048 / spp renders of spp samples,
constexpr int min_renders = 8;           // and at least 8, so that the spread between them is known

struct bench_scene {
    std::string name;
    scene s;
};

scene diffuse_under_a_sun(int width, int height) {
    scene s = load_scene({std::string(IBLAB_SCENES) + "/default.json",
                          std::string(IBLAB_SCENES) + "/env/sunset.exr", width, height});
    for (material& m : s.materials) {
        vec3 albedo = m.type == material_type::lambertian ? m.base_color : vec3(0.8f);
        m = material{m.name, material_type::lambertian, albedo, -1, 1.5f, 0, 0};
    }
    return s;
}

render_result render_direct(const scene& s, const bvh& accel, int spp, uint64_t seed, bool ids) {
    render_options o;
    o.integrator = integrator_type::direct;
    o.spp = spp;
    o.seed = seed;
    o.quiet = true;
    if (ids) o.aovs = {aov_kind::mesh_id};
    return render(s, accel, o);
}

// One half of the reference, rendered once and cached under the build folder.
image reference_half(const bench_scene& b, const bvh& accel, int spp, uint64_t seed, image* ids) {
    namespace fs = std::filesystem;
    fs::path dir = fs::path(IBLAB_BUILD_DIR) / "convergence_reference";
    fs::create_directories(dir);
    fs::path file =
        dir / fmt::format("{}_{}x{}_{}spp_seed{}.exr", b.name, b.s.film.width, b.s.film.height, spp, seed);
    if (fs::exists(file)) {
        if (ids) *ids = *read_layer(file.string(), "mesh_id");
        return *read_layer(file.string(), "");
    }
    fmt::print("  rendering the reference: {} spp, seed {} (cached as {})\n", spp, seed, file.string());
    std::fflush(stdout);
    render_result r = render_direct(b.s, accel, spp, seed, true);
    std::string tmp = file.string() + ".tmp";
    write_exr(tmp, {{"", &r.beauty}, {"mesh_id", &r.layers[0].second}});
    fs::rename(tmp, file);
    if (ids) *ids = r.layers[0].second;
    return r.beauty;
}

// relMSE of a against b over the masked pixels, each pixel's denominator from `reference`.
double relmse(const image& a, const image& b, const image& reference, const std::vector<bool>& mask) {
    double sum = 0;
    size_t count = 0;
    for (size_t p = 0; p < mask.size(); ++p) {
        if (!mask[p]) continue;
        for (int c = 0; c < 3; ++c) {
            double r = double(reference.data[p * 3 + size_t(c)]);
            double d = double(a.data[p * 3 + size_t(c)]) - double(b.data[p * 3 + size_t(c)]);
            sum += d * d / (r * r + relmse_epsilon);
            ++count;
        }
    }
    return count ? sum / double(count) : 0;
}

// Least-squares slope of log y against log x, and its standard error when each y[i] has the
// standard error y_error[i]: the slope is sum_i w_i log y_i with w_i = (log x_i - mean) /
// sum_j (log x_j - mean)^2, and log y_i's error is about y_error[i] / y[i].
struct slope_fit {
    double slope = 0, standard_error = 0;
};
slope_fit log_log_slope(const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& y_error) {
    double mean = 0;
    for (double v : x) mean += std::log(v) / double(x.size());
    double sxx = 0;
    for (double v : x) sxx += (std::log(v) - mean) * (std::log(v) - mean);
    slope_fit fit;
    double variance = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        double w = (std::log(x[i]) - mean) / sxx;
        fit.slope += w * std::log(y[i]);
        variance += w * w * (y_error[i] / y[i]) * (y_error[i] / y[i]);
    }
    fit.standard_error = std::sqrt(variance);
    return fit;
}

// The mean of values and the standard error of that mean.
struct mean_error {
    double mean = 0, standard_error = 0;
};
mean_error mean_and_error(const std::vector<double>& values) {
    mean_error m;
    for (double v : values) m.mean += v / double(values.size());
    double squares = 0;
    for (double v : values) squares += (v - m.mean) * (v - m.mean);
    if (values.size() > 1)
        m.standard_error = std::sqrt(squares / double(values.size() - 1) / double(values.size()));
    return m;
}

void run(const bench_scene& b, int ref_spp) {
    bvh accel(b.s);
    image ids;
    image a = reference_half(b, accel, ref_spp / 2, 1001, &ids);
    image half_b = reference_half(b, accel, ref_spp / 2, 1002, nullptr);
    image reference = a;
    for (size_t i = 0; i < reference.data.size(); ++i) reference.data[i] = (a.data[i] + half_b.data[i]) / 2;
    std::vector<bool> mask(size_t(ids.width) * size_t(ids.height));
    size_t objects = 0;
    for (size_t p = 0; p < mask.size(); ++p) objects += mask[p] = ids.data[p] != id_background;
    double floor = relmse(a, half_b, reference, mask) / 4;

    fmt::print("\n{}: direct, {}x{}, {} object pixels, reference {} spp (its own relMSE {:.3e})\n", b.name,
               b.s.film.width, b.s.film.height, objects, ref_spp, floor);
    // The meshes' own pixels (the id layer holds the glTF mesh of each pixel's first hit); a glTF
    // mesh of several primitives is one row.
    struct mesh_pixels {
        std::string name;
        std::vector<bool> mask;
        size_t pixels = 0;
        double floor = 0;
        std::vector<double> errors, standard_errors;  // per level
    };
    std::vector<mesh_pixels> meshes;
    std::vector<int> done;
    for (const mesh& m : b.s.meshes) {
        if (std::find(done.begin(), done.end(), m.gltf_mesh) != done.end()) continue;
        done.push_back(m.gltf_mesh);
        mesh_pixels own{m.name, std::vector<bool>(mask.size()), 0, 0, {}, {}};
        for (size_t p = 0; p < own.mask.size(); ++p)
            own.pixels += own.mask[p] = ids.data[p] == float(m.gltf_mesh);
        if (own.pixels == 0) continue;
        own.floor = relmse(a, half_b, reference, own.mask) / 4;
        meshes.push_back(std::move(own));
    }

    fmt::print("{:>6} {:>8} {:>12} {:>12} {:>10} {:>10} {:>14} {:>10}\n", "spp", "renders", "relMSE",
               "corrected", "+-", "seconds", "relMSE x s", "fall x");
    std::vector<double> spps, errors, standard_errors;
    double previous = 0;
    for (int spp : {16, 64, 256, 1024}) {
        // Every level averages the relMSE of 2048 / spp independent renders: the same cost, and
        // about the same noise, at each level. With one render per level, the rough gold's
        // relMSE at 16 spp differed 1.6x between two samplers that 8 seeds each put 6% apart.
        // At least 8: with the 2 renders of 1024 spp that 2048 / spp gives, the slope moved by
        // about 0.01 between runs, as much as it was meant to tell apart.
        int renders = std::max(samples_per_level / spp, min_renders);
        double seconds = 0;
        std::vector<double> raw;
        std::vector<std::vector<double>> own_raw(meshes.size());
        for (int k = 0; k < renders; ++k) {
            render_result r = render_direct(b.s, accel, spp, 7 + uint64_t(spp) + 7919 * uint64_t(k), false);
            seconds += r.seconds - r.setup_seconds;
            raw.push_back(relmse(r.beauty, reference, reference, mask));
            for (size_t m = 0; m < meshes.size(); ++m)
                own_raw[m].push_back(relmse(r.beauty, reference, reference, meshes[m].mask));
        }
        seconds /= renders;
        mean_error level = mean_and_error(raw);
        double corrected = level.mean - floor;
        fmt::print("{:>6} {:>8} {:>12.4e} {:>12.4e} {:>10.2e} {:>10.3f} {:>14.4e} {:>10}\n", spp, renders,
                   level.mean, corrected, level.standard_error, seconds, corrected * seconds,
                   previous > 0 ? fmt::format("{:.2f}", previous / corrected) : "");
        std::fflush(stdout);
        previous = corrected;
        spps.push_back(spp);
        errors.push_back(std::max(corrected, 1e-30));
        standard_errors.push_back(level.standard_error);
        for (size_t m = 0; m < meshes.size(); ++m) {
            mean_error own = mean_and_error(own_raw[m]);
            meshes[m].errors.push_back(std::max(own.mean - meshes[m].floor, 1e-30));
            meshes[m].standard_errors.push_back(own.standard_error);
        }
    }
    slope_fit fit = log_log_slope(spps, errors, standard_errors);
    fmt::print(
        "slope of log relMSE vs log spp: {:.3f} +- {:.3f} (corrected; +- one standard error from the "
        "renders' spread), goal: steeper than -1.2\n",
        fit.slope, fit.standard_error);

    fmt::print("{:>16} {:>8} {:>12} {:>12} {:>8} {:>8}\n", "mesh", "pixels", "relMSE 16", "relMSE 1024",
               "slope", "+-");
    for (const mesh_pixels& m : meshes) {
        slope_fit own = log_log_slope(spps, m.errors, m.standard_errors);
        fmt::print("{:>16} {:>8} {:>12.4e} {:>12.4e} {:>8.3f} {:>8.3f}\n", m.name, m.pixels, m.errors.front(),
                   m.errors.back(), own.slope, own.standard_error);
    }
}

}  // namespace

int main() {
    int width = 128, height = 96, ref_spp = 8192;
    if (const char* size = getenv("BENCH_CONVERGENCE_SIZE")) std::sscanf(size, "%dx%d", &width, &height);
    if (const char* spp = getenv("BENCH_CONVERGENCE_REF_SPP")) ref_spp = std::max(2, std::atoi(spp));
    fmt::print("bench_convergence on {}\n", cpu_model());
    std::vector<bench_scene> scenes;
    scenes.push_back(
        {"default", load_scene({std::string(IBLAB_SCENES) + "/default.json", "", width, height})});
    scenes.push_back({"diffuse_sun", diffuse_under_a_sun(width, height)});
    for (const bench_scene& b : scenes) run(b, ref_spp);
    return 0;
}
