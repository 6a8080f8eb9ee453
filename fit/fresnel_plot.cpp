#include "fit/fresnel_plot.h"

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "approx/fresnel_schlick.h"
#include "core/error.h"
#include "core/output_files.h"
#include "core/python_script.h"
#include "renderer/fresnel.h"

namespace iblab {

namespace {

// The script lives in the source tree (IBLAB_SOURCE_DIR is a compile definition of this library).
std::string plot_script() {
    return std::string(IBLAB_SOURCE_DIR) + "/fit/plot_fresnel.py";
}

}  // namespace

void write_fresnel_plot(const std::string& path, double ior, bool inside, double fitted_eta,
                        double fitted_power, const std::string& title) {
    namespace fs = std::filesystem;
    const std::string script = plot_script();
    if (!fs::exists(script)) throw error(script, "the plot script is missing from the source tree");

    // every curve here, over 0.1-degree steps of the incident angle
    const double eta = inside ? ior : 1 / ior;
    const int steps = 900;
    std::vector<double> degrees, exact;
    std::vector<std::vector<double>> f(3), err(3);
    const double etas[3] = {eta, eta, fitted_eta}, powers[3] = {5, 10, fitted_power};
    for (int k = 0; k <= steps; ++k) {
        double deg = 90.0 * k / steps;
        double cos_i = std::max(0.0, std::cos(deg * std::numbers::pi / 180));
        double e = fresnel_dielectric(cos_i, eta);
        degrees.push_back(deg);
        exact.push_back(e);
        for (int c = 0; c < 3; ++c) {
            f[size_t(c)].push_back(fresnel_schlick(cos_i, etas[c], powers[c]));
            err[size_t(c)].push_back(f[size_t(c)].back() - e);
        }
    }
    nlohmann::json curves = nlohmann::json::array();
    curves.push_back(
        {{"label", fmt::format("exact Fresnel, n = {:g}", ior)}, {"F", exact}, {"error", nullptr}});
    const std::string labels[3] = {
        fmt::format("Schlick, eta = {:.4f}, p = 5 (default)", eta),
        fmt::format("Schlick, eta = {:.4f}, p = 10 (the lecture's)", eta),
        fmt::format("Schlick fitted, eta = {:.4f}, p = {:.3f}", fitted_eta, fitted_power)};
    for (int c = 0; c < 3; ++c)
        curves.push_back({{"label", labels[c]}, {"F", f[size_t(c)]}, {"error", err[size_t(c)]}});
    nlohmann::json data = {
        {"title", title},
        {"xlabel", inside ? "incident angle inside the glass (degrees)" : "incident angle (degrees)"},
        {"angle_deg", degrees},
        {"curves", curves},
        {"critical_angle_deg",
         inside ? nlohmann::json(std::asin(1 / ior) * 180 / std::numbers::pi) : nlohmann::json(nullptr)},
    };

    const std::string data_file = path + ".curves.json", stderr_file = path + ".stderr";
    struct cleanup {
        std::string a, b;
        ~cleanup() {
            std::error_code ignored;
            fs::remove(a, ignored);
            fs::remove(b, ignored);
        }
    } remove_scratch{data_file, stderr_file};
    write_text(data_file, data.dump() + "\n");
    run_python_script(plot_python, {script, data_file, path}, stderr_file, "plotting");
    if (!fs::exists(path)) throw error(script, "wrote no plot");
}

}  // namespace iblab
