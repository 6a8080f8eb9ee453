#include "fit/image_fit.h"

#include <ceres/ceres.h>
#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "compare/metrics.h"
#include "core/error.h"
#include "core/output_files.h"
#include "core/stopwatch.h"
#include "core/version.h"
#include "fit/fresnel_plot.h"
#include "renderer/render.h"

namespace iblab {

namespace {

const material* first_glass(const scene& s) {
    for (const material& m : s.materials)
        if (m.type == material_type::dielectric) return &m;
    return nullptr;
}

// The parameter vector: eta (1) or etas (3), then power (1), in the order of `parameters`.
struct parameter_layout {
    std::vector<image_fit_parameter> parameters;

    int size() const {
        int n = 0;
        for (image_fit_parameter p : parameters) n += p == image_fit_parameter::etas ? 3 : 1;
        return n;
    }
    std::vector<double> from(const approx_options& o, vec3 etas) const {
        std::vector<double> x;
        for (image_fit_parameter p : parameters) switch (p) {
                case image_fit_parameter::eta: x.push_back(etas.y); break;
                case image_fit_parameter::etas:
                    for (int c = 0; c < 3; ++c) x.push_back(etas[c]);
                    break;
                case image_fit_parameter::power: x.push_back(o.fresnel_power); break;
            }
        return x;
    }
    void apply(const double* x, approx_options& o) const {
        for (image_fit_parameter p : parameters) switch (p) {
                case image_fit_parameter::eta:
                    o.eta = float(*x++);
                    o.etas.reset();
                    break;
                case image_fit_parameter::etas:
                    o.etas = vec3(float(x[0]), float(x[1]), float(x[2]));
                    x += 3;
                    break;
                case image_fit_parameter::power: o.fresnel_power = float(*x++); break;
            }
    }
};

// The residuals approx - reference over every glass pixel's channels, for a parameter vector.
struct glass_residuals {
    const scene& s;
    const bvh& accel;
    const approx_precomputation& pre;
    const image& reference;
    const std::vector<int>& pixels;
    const approx_options& base;
    const parameter_layout& layout;
    int* evaluations;

    bool operator()(double const* const* x, double* residuals) const {
        approx_options o = base;
        layout.apply(x[0], o);
        evaluate(o, residuals);
        return true;
    }
    void evaluate(const approx_options& o, double* residuals) const {
        ++*evaluations;
        approx_frame frame = begin_frame(s, accel, o, pre);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels.size()),
                          [&](const tbb::blocked_range<size_t>& r) {
                              for (size_t k = r.begin(); k != r.end(); ++k) {
                                  int x = pixels[k] % s.film.width, y = pixels[k] / s.film.width;
                                  vec3 c = shade_pixel(frame, x, y);
                                  for (int ch = 0; ch < 3; ++ch)
                                      residuals[3 * k + size_t(ch)] = double(c[ch] - reference.at(x, y, ch));
                              }
                          });
    }
};

void measure(const std::vector<double>& residuals, const image& reference, const std::vector<int>& pixels,
             double& rms, double& relmse) {
    double sq = 0, rel = 0;
    for (size_t k = 0; k < pixels.size(); ++k)
        for (int c = 0; c < 3; ++c) {
            double r = residuals[3 * k + size_t(c)], ref = reference.data[size_t(pixels[k]) * 3 + size_t(c)];
            sq += r * r;
            rel += r * r / (ref * ref + relmse_epsilon);
        }
    double n = double(residuals.size());
    rms = n > 0 ? std::sqrt(sq / n) : 0;
    relmse = n > 0 ? rel / n : 0;
}

}  // namespace

std::vector<image_fit_parameter> parse_image_fit_parameters(const std::string& list) {
    std::vector<image_fit_parameter> out = parse_enum_list<image_fit_parameter>(list, "--params");
    bool eta = std::find(out.begin(), out.end(), image_fit_parameter::eta) != out.end();
    bool etas = std::find(out.begin(), out.end(), image_fit_parameter::etas) != out.end();
    if (eta && etas)
        throw error("--params", "give eta (one for all channels) or etas (one per channel), not both");
    return out;
}

std::vector<int> glass_pixels(const scene& s, const bvh& accel, const approx_options& o) {
    const int width = s.film.width, height = s.film.height;
    const float tan_half_fov = std::tan(s.camera.yfov / 2);
    std::vector<uint8_t> glass(size_t(width) * height);
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
        for (int y = rows.begin(); y != rows.end(); ++y)
            for (int x = 0; x < width; ++x) {
                bool all = true;
                for (int i = 0; i < o.spp && all; ++i) {
                    sampler pixel = pixel_sampler(o.seed, x, y, width, uint32_t(i));
                    std::optional<hit> h = accel.intersect(camera_ray(s, pixel, x, y, tan_half_fov));
                    all = h && s.materials[size_t(s.meshes[size_t(h->mesh)].material)].type ==
                                   material_type::dielectric;
                }
                glass[size_t(y) * width + x] = all;
            }
    });
    std::vector<int> out;
    for (size_t p = 0; p < glass.size(); ++p)
        if (glass[p]) out.push_back(int(p));
    return out;
}

image_fit_result fit_image(const scene& s, const bvh& accel, const image& reference,
                           const image_fit_options& options) {
    IBLAB_CHECK(reference.width == s.film.width && reference.height == s.film.height &&
                reference.channels == 3);
    const material* glass = first_glass(s);
    if (!glass) throw error(s.source, "has no glass (no dielectric material) to fit");
    std::vector<int> pixels = glass_pixels(s, accel, options.approx);
    if (pixels.empty()) throw error(s.source, "its camera sees no pixel wholly of glass");
    image_fit_result result;
    result.glass_pixels = int(pixels.size());
    const approx_options& base = options.approx;
    std::vector<int> glass_materials;  // all that is shaded: nothing is baked or prefiltered for the rest
    for (int i = 0; i < int(s.materials.size()); ++i)
        if (s.materials[size_t(i)].type == material_type::dielectric) glass_materials.push_back(i);
    approx_precomputation pre = precompute_approx(s, accel, base, glass_materials);
    parameter_layout layout{options.parameters};
    glass_residuals residuals{s, accel, pre, reference, pixels, base, layout, &result.evaluations};

    result.etas_before = material_etas(*glass, base);
    result.power_before = base.fresnel_power;
    std::vector<double> x = layout.from(base, result.etas_before);
    std::vector<double> r(3 * pixels.size());
    residuals.evaluate(base, r.data());
    measure(r, reference, pixels, result.rms_before, result.relmse_before);

    // numeric derivatives: the renders are deterministic, and a step of 1e-4 (relative) spans
    // the bilinear lookups' kinks rather than falling between them
    ceres::NumericDiffOptions diff;
    diff.relative_step_size = 1e-4;
    auto* cost = new ceres::DynamicNumericDiffCostFunction<glass_residuals, ceres::CENTRAL>(
        new glass_residuals(residuals), ceres::TAKE_OWNERSHIP, diff);
    cost->AddParameterBlock(int(x.size()));
    cost->SetNumResiduals(int(r.size()));
    ceres::Problem problem;
    problem.AddResidualBlock(cost, nullptr, x.data());
    int i = 0;
    for (image_fit_parameter p : options.parameters)
        for (int k = 0; k < (p == image_fit_parameter::etas ? 3 : 1); ++k, ++i) {
            bool power = p == image_fit_parameter::power;
            x[size_t(i)] = std::clamp(x[size_t(i)], power ? options.power_min : options.eta_min,
                                      power ? options.power_max : options.eta_max);
            problem.SetParameterLowerBound(x.data(), i, power ? options.power_min : options.eta_min);
            problem.SetParameterUpperBound(x.data(), i, power ? options.power_max : options.eta_max);
        }
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.max_num_iterations = 50;
    solver.function_tolerance = 1e-12;
    solver.parameter_tolerance = 1e-10;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    result.summary = summary.BriefReport();
    result.converged = summary.termination_type == ceres::CONVERGENCE;

    approx_options fitted = base;
    layout.apply(x.data(), fitted);
    result.etas_after = material_etas(*glass, fitted);
    result.power_after = fitted.fresnel_power;
    residuals.evaluate(fitted, r.data());
    measure(r, reference, pixels, result.rms_after, result.relmse_after);
    return result;
}

void fit_image_command(const fit_image_command_options& options) {
    namespace fs = std::filesystem;
    auto start = stopwatch_clock::now();
    if (fs::path(options.output).extension() != ".json")
        throw error(options.output, "the output must be a .json file");
    scene s = load_scene(options.scene);
    image reference = load_beauty(options.reference);
    if (reference.width != s.film.width || reference.height != s.film.height)
        throw error(options.reference,
                    fmt::format("is {}x{}, but the scene's film is {}x{} (give --width and --height)",
                                reference.width, reference.height, s.film.width, s.film.height));
    bvh accel(s);
    image_fit_result r = fit_image(s, accel, reference, options.fit);
    const material& glass = *first_glass(s);

    nlohmann::json parameters = nlohmann::json::array();
    for (image_fit_parameter p : options.fit.parameters) parameters.push_back(to_string(p));
    auto etas = [](vec3 e) { return nlohmann::json{e.x, e.y, e.z}; };
    nlohmann::json info = {
        {"program", "iblab fit image"},
        {"version", IBLAB_VERSION},
        {"scene", options.scene.path},
        {"reference", options.reference},
        {"parameters", parameters},
        {"eta", r.etas_after.y},
        {"etas", etas(r.etas_after)},
        {"power", r.power_after},
        {"glass_pixels", r.glass_pixels},
        {"spp", options.fit.approx.spp},
        {"eval", options.fit.approx.eval == evaluation::vertex ? "vertex" : "pixel"},
        {"before",
         {{"etas", etas(r.etas_before)},
          {"power", r.power_before},
          {"rms", r.rms_before},
          {"relmse", r.relmse_before}}},
        {"after",
         {{"etas", etas(r.etas_after)},
          {"power", r.power_after},
          {"rms", r.rms_after},
          {"relmse", r.relmse_after}}},
        {"error",
         "approx - reference over every channel of the pixels whose every approx sample meets glass"},
        {"bounds",
         {{"eta", {options.fit.eta_min, options.fit.eta_max}},
          {"power", {options.fit.power_min, options.fit.power_max}}}},
        {"converged", r.converged},
        {"evaluations", r.evaluations},
        {"ceres_summary", r.summary},
    };
    const std::string plot = fs::path(options.output).replace_extension(".png").string();
    info["plot"] = fs::path(plot).filename().string();
    std::string title = fmt::format("Schlick fitted to {} (glass pixels), n = {:g}",
                                    fs::path(options.reference).filename().string(), glass.ior);
    write_outputs({{plot,
                    [&](const std::string& p) {
                        write_fresnel_plot(p, glass.ior, false, r.etas_after.y, r.power_after, title);
                    }},
                   {options.output, [&](const std::string& p) {
                        info["seconds"] = seconds_since(start);
                        write_text(p, info.dump(2) + "\n");
                    }}});
    fmt::print(
        "eta {:.5f} ({:.5f}, {:.5f}, {:.5f}), power {:.4f}; RMS {:.4g} -> {:.4g} over {} glass pixels\n",
        r.etas_after.y, r.etas_after.x, r.etas_after.y, r.etas_after.z, r.power_after, r.rms_before,
        r.rms_after, r.glass_pixels);
}

}  // namespace iblab
