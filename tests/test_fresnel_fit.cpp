// The Ceres fit of Schlick's eta and power: it recovers synthetic Schlick data, agrees with a
// brute-force grid search on the exact Fresnel, handles total internal reflection from inside,
// depends on the measure, and `iblab fit fresnel` writes its .json and plot, or nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "approx/fresnel_schlick.h"
#include "core/error.h"
#include "fit/fit_command.h"
#include "fit/fresnel_fit.h"
#include "fit/fresnel_plot.h"
#include "fit/glass_angles.h"
#include "renderer/fresnel.h"
#include "tests/temp_files.h"

namespace iblab {
namespace {

namespace fs = std::filesystem;

using testing::temp_dir;

// The weighted squared error the fit minimizes, computed here on its own.
double objective(const std::vector<fresnel_sample>& samples, double eta, double power) {
    double sum = 0;
    for (const fresnel_sample& s : samples) {
        double r = fresnel_schlick(s.cos_i, eta, power) - s.target;
        sum += s.weight * r * r;
    }
    return sum;
}

TEST(fresnel_fit, recovers_synthetic_schlick) {
    struct truth {
        bool inside;
        double eta, power;
    };
    for (truth t : {truth{false, 0.7, 6.3}, truth{false, 0.55, 3.2}, truth{true, 1.4, 4.5}}) {
        SCOPED_TRACE(t.eta);
        fresnel_fit_options o;
        o.inside = t.inside;
        o.samples = 256;
        std::vector<fresnel_sample> samples = exact_fresnel_samples(o);
        for (fresnel_sample& s : samples) s.target = fresnel_schlick(s.cos_i, t.eta, t.power);
        fresnel_fit_result r = fit_schlick(samples, o);
        EXPECT_NEAR(r.eta, t.eta, 1e-6) << r.summary;
        EXPECT_NEAR(r.power, t.power, 1e-6) << r.summary;
        EXPECT_LT(r.rms_after, 1e-9);
    }
}

TEST(fresnel_fit, agrees_with_a_brute_force_grid_search) {
    fresnel_fit_options o;  // n = 1.5, outside-in, uniform in cos
    o.samples = 256;
    fresnel_fit_result r = fit_fresnel(o);
    ASSERT_TRUE(r.converged) << r.summary;

    // A grid over the bounds, then finer grids about the best point, down to 1e-5.
    double eta_lo = 0.2, eta_hi = 1, p_lo = 0.5, p_hi = 20;
    double best_eta = 0, best_p = 0;
    for (int level = 0; level < 6; ++level) {
        const int n = 40;
        double best = INFINITY;
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
                double eta = eta_lo + (eta_hi - eta_lo) * i / n, p = p_lo + (p_hi - p_lo) * j / n;
                double e = objective(r.samples, eta, p);
                if (e < best) best = e, best_eta = eta, best_p = p;
            }
        double de = 2 * (eta_hi - eta_lo) / n, dp = 2 * (p_hi - p_lo) / n;
        eta_lo = best_eta - de, eta_hi = best_eta + de, p_lo = best_p - dp, p_hi = best_p + dp;
    }
    EXPECT_NEAR(r.eta, best_eta, 1e-3);
    EXPECT_NEAR(r.power, best_p, 1e-3);
    EXPECT_LE(objective(r.samples, r.eta, r.power), objective(r.samples, best_eta, best_p) * (1 + 1e-9));
    EXPECT_LT(r.rms_after, r.rms_before);
    EXPECT_TRUE(r.covariance_ok);
    EXPECT_GT(r.sigma_eta, 0);
    EXPECT_GT(r.sigma_power, 0);
}

TEST(fresnel_fit, inside_handles_total_internal_reflection) {
    fresnel_fit_options o;
    o.inside = true;
    o.samples = 512;
    fresnel_fit_result r = fit_fresnel(o);
    const double cos_critical = std::sqrt(1 - 1 / (o.ior * o.ior));  // sin = 1 / n
    int tir = 0;
    for (const fresnel_sample& s : r.samples) {
        ASSERT_TRUE(std::isfinite(s.target));
        if (s.cos_i < cos_critical - 1e-9) {
            EXPECT_EQ(s.target, 1.0) << s.cos_i;
            ++tir;
        }
    }
    EXPECT_GT(tir, 300);  // about 74.5% of uniform cos lies past the critical angle
    for (double v : {r.eta, r.power, r.sigma_eta, r.sigma_power, r.rms_before, r.rms_after, r.max_after})
        EXPECT_TRUE(std::isfinite(v)) << r.summary;
    EXPECT_GT(r.eta, 1);
    EXPECT_LT(r.eta, 3);
    EXPECT_GT(r.power, 0.5);
    EXPECT_LT(r.power, 20);
    EXPECT_LT(r.rms_after, r.rms_before);
}

TEST(fresnel_fit, the_measure_matters) {
    fresnel_fit_options o;
    o.samples = 256;
    fresnel_fit_result by_cos = fit_fresnel(o);
    o.measure = angle_measure::uniform_angle;
    fresnel_fit_result by_angle = fit_fresnel(o);
    EXPECT_GT(std::abs(by_cos.power - by_angle.power) + std::abs(by_cos.eta - by_angle.eta), 0.01)
        << by_cos.eta << " " << by_cos.power << " vs " << by_angle.eta << " " << by_angle.power;
    // A histogram all in one bin puts the whole measure there.
    o.measure = angle_measure::histogram;
    o.cos_histogram = {0, 0, 0, 5};
    std::vector<fresnel_sample> samples = exact_fresnel_samples(o);
    double total = 0;
    for (const fresnel_sample& s : samples) {
        EXPECT_GE(s.cos_i, 0.75);
        total += s.weight;
    }
    EXPECT_NEAR(total, 1, 1e-12);
}

TEST(fresnel_fit, scene_glass_angles_of_the_default_scene) {
    scene s = load_scene({std::string(IBLAB_SCENES) + "/default.json", "", 80, 60});
    bvh accel(s);
    for (bool inside : {false, true}) {
        glass_angles a = scene_glass_angles(s, accel, inside);
        EXPECT_EQ(a.pixels, 80 * 60);
        EXPECT_GT(a.glass_pixels, 20);
        EXPECT_GT(a.cosines.size(), size_t(a.glass_pixels) * 9 / 10);
        for (double c : a.cosines) ASSERT_TRUE(c >= 0 && c <= 1) << c;
    }
}

using testing::run_iblab;
using testing::run_result;

TEST(fresnel_fit, command_writes_json_and_png) {
    temp_dir dir;
    run_result r = run_iblab(
        {"fit", "fresnel", "--ior", "1.5", "--samples", "256", "-o", dir.file("out/fit.json")}, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream in(dir.file("out/fit.json"));
    nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_TRUE(std::isfinite(j["eta"].get<double>()));
    EXPECT_TRUE(std::isfinite(j["power"].get<double>()));
    EXPECT_LT(j["after"]["rms"].get<double>(), j["before"]["rms"].get<double>());
    EXPECT_NE(j["formal_sigma"]["label"].get<std::string>().find("formal"), std::string::npos);
    std::ifstream png(dir.file("out/fit.png"), std::ios::binary);
    char magic[8] = {};
    png.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG");
    for (const auto& entry : fs::directory_iterator(dir.file("out")))
        EXPECT_TRUE(entry.path().filename() == "fit.json" || entry.path().filename() == "fit.png")
            << "left behind: " << entry.path();
}

TEST(fresnel_fit, bad_weight_is_one_error_line_and_no_output) {
    temp_dir dir;
    run_result r = run_iblab({"fit", "fresnel", "--weight", "bogus", "-o", dir.file("out/fit.json")}, dir);
    EXPECT_NE(r.status, 0);
    EXPECT_EQ(r.err.rfind("iblab: error: --weight: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("'bogus'"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("out")));
}

TEST(fresnel_fit, a_failed_plot_throws_and_leaves_nothing) {
    temp_dir dir;
    fs::create_directories(dir.file("plot.png"));  // matplotlib cannot save over a folder
    try {
        write_fresnel_plot(dir.file("plot.png"), 1.5, false, 0.67, 5, "x");
        ADD_FAILURE() << "no error";
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("plotting with /usr/bin/python3 failed"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 1);
}

}  // namespace
}  // namespace iblab

namespace iblab {
namespace {

// The inside fit (n = 1.5, uniform in cos) by an independent fit: scipy's adaptive quad with the
// two critical angles as breakpoints, minimized by Nelder-Mead and by Powell (both agree to 1e-9).
constexpr double independent_eta = 1.4994163, independent_power = 4.8701003;

TEST(fresnel_fit, inside_default_quadrature_is_converged_across_the_critical_angle) {
    fresnel_fit_options o;
    o.inside = true;
    fresnel_fit_result by_default = fit_fresnel(o);
    o.samples = 20000;
    fresnel_fit_result dense = fit_fresnel(o);
    ASSERT_TRUE(by_default.converged && dense.converged) << by_default.summary;
    EXPECT_NEAR(by_default.eta, dense.eta, 1e-5);
    EXPECT_NEAR(by_default.power, dense.power, 1e-4);
    EXPECT_NEAR(by_default.eta, independent_eta, 1e-4);
    EXPECT_NEAR(by_default.power, independent_power, 1e-4);
    // the weights still sum to 1, and the TIR side keeps its share: 1 - cos_c of the measure
    o.samples = 1024;
    double total = 0, tir = 0, cos_c = std::sqrt(1 - 1 / (1.5 * 1.5));
    for (const fresnel_sample& s : exact_fresnel_samples(o)) {
        total += s.weight;
        if (s.cos_i < cos_c) tir += s.weight;
    }
    EXPECT_NEAR(total, 1, 1e-12);
    EXPECT_NEAR(tir, cos_c, 1e-12);
}

TEST(fresnel_fit, the_plain_midpoint_rule_would_not_have_been) {
    // What the issue measured: 1024 midpoints across the kink put power 0.07 off. The same
    // objective by hand on midpoints, at the converged answer and at the old one: the old one
    // minimizes the midpoint objective better, i.e. the midpoint rule biases the fit.
    std::vector<fresnel_sample> midpoints;
    for (int k = 0; k < 1024; ++k) {
        double c = (k + 0.5) / 1024;
        midpoints.push_back({c, fresnel_dielectric(c, 1.5), 1.0 / 1024});
    }
    EXPECT_LT(objective(midpoints, 1.49870, 4.804), objective(midpoints, independent_eta, independent_power));
}

TEST(fresnel_fit, a_rank_deficient_covariance_has_no_sigma_and_glog_stays_quiet) {
    // every sample under total internal reflection for any eta near 1.5: no residual moves
    fresnel_fit_options o;
    o.inside = true;
    o.measure = angle_measure::histogram;
    o.cos_histogram = {1, 0, 0, 0};  // cos in [0, 0.25]: far past the critical angle
    ::testing::internal::CaptureStderr();
    fresnel_fit_result r = fit_fresnel(o);
    std::string printed = ::testing::internal::GetCapturedStderr();
    EXPECT_FALSE(r.covariance_ok) << r.eta << " " << r.power << " " << r.sigma_eta << " " << r.sigma_power
                                  << " " << r.summary;
    EXPECT_EQ(printed, "");  // no "WARNING: Logging before InitGoogleLogging() ..."
    fit_fresnel_result f;
    f.fit = o;
    f.result = r;
    nlohmann::json j = to_json(f);
    EXPECT_TRUE(j["formal_sigma"]["eta"].is_null() && j["formal_sigma"]["power"].is_null());
    EXPECT_NE(j["formal_sigma"]["label"].get<std::string>().find("sigma unavailable"), std::string::npos);
    EXPECT_NE(fit_fresnel_summary(r).find("sigma unavailable"), std::string::npos);
}

}  // namespace
}  // namespace iblab
