// The sweeps of SH ringing, AO separation, refraction and parallax, and `iblab sweep all --quick`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sweep/sweep.h"
#include "temp_files.h"
#include "test_sweep.h"

namespace iblab {
namespace {

TEST(sweep, sh_goes_negative_past_its_stated_sun_and_non_negative_removes_it) {
    sweep_result r = run_quick(sweep_kind::sh_ringing);
    EXPECT_EQ(r.non_finite, 0);
    ASSERT_TRUE(r.details["negative_onset_none"].is_number());
    const double onset = r.details["negative_onset_none"];
    EXPECT_GT(onset, 1);
    EXPECT_LT(onset, 1e5);
    const sweep_chart& neg = chart_named(r, "negative_fraction");
    const sweep_series& none = series_named(neg, "SH9, window none");
    for (size_t i = 0; i < none.x.size(); ++i) {
        if (none.x[i] < onset) {
            EXPECT_EQ(none.y[i], 0) << none.x[i];
        }
        if (none.x[i] > 2 * onset) {
            EXPECT_GT(none.y[i], 0) << none.x[i];
        }
    }
    EXPECT_GT(none.y.back(), 0.05);
    for (double f : series_named(neg, "SH9, window non-negative").y) EXPECT_EQ(f, 0);
    EXPECT_GT(r.details["non_negative_lowest_over_mean"].get<double>(), -1e-3);
    EXPECT_NE(r.summary.find("first goes negative at a sun "), std::string::npos) << r.summary;
}

TEST(sweep, ao_times_e_is_exact_under_a_uniform_sky_and_errs_as_the_occluder_grows) {
    sweep_result r = run_quick(sweep_kind::ao_separation);
    EXPECT_EQ(r.non_finite, 0);
    const sweep_chart& err = chart_named(r, "error_vs_size");
    for (const char* shape : {"wall", "canopy"}) {
        // uniform sky: AO x E is the visible irradiance for every occluder, none included
        for (double e : series_named(err, std::string(shape) + ", uniform sky").y)
            EXPECT_LT(std::abs(e), 1e-3);
        // under the sun: exact with no occluder, worse as the occluder grows
        const sweep_series& sun = series_named(err, std::string(shape) + ", sun-dominated map");
        EXPECT_LT(std::abs(sun.y[0]), 1e-3);
        EXPECT_GT(std::abs(sun.y[sun.y.size() / 4]), std::abs(sun.y[1]));
        EXPECT_GT(std::abs(sun.y.back()), std::abs(sun.y[sun.y.size() / 4]));
    }
    // the canopy's AO is cos^2 of its half-angle
    const sweep_series& cap = series_named(chart_named(r, "ao_vs_size"), "canopy");
    for (size_t i = 0; i < cap.x.size(); ++i) {
        double c = std::cos(cap.x[i] * M_PI / 180);
        EXPECT_NEAR(cap.y[i], c * c, 5e-3) << cap.x[i];
    }
}

TEST(sweep, refraction_single_interface_against_two) {
    // the slab's exit ray is parallel to the incident one, and its shift vanishes with the thickness
    for (double deg : {0.0, 30.0, 60.0, 89.0}) {
        double t = deg * M_PI / 180;
        vec3 d{float(std::sin(t)), float(-std::cos(t)), 0};
        slab_exit e = trace_slab(d, 1.5, 1e-6);
        EXPECT_GT(dot(e.direction, d), 1 - 1e-6) << deg;
        EXPECT_LT(e.offset, 1e-6) << deg;
    }
    sweep_result r = run_quick(sweep_kind::refraction);
    EXPECT_EQ(r.non_finite, 0);
    const sweep_chart &slab = chart_named(r, "slab_error"), &sphere = chart_named(r, "sphere_error");
    // single-interface refraction matches the thin slab's exit direction at n = 1 and at normal incidence
    for (double e : series_named(slab, "n = 1.00").y) EXPECT_LT(e, 1e-3);
    for (const sweep_series& s : slab.series) EXPECT_LT(s.y[0], 1e-3) << s.label;
    // and misses it by theta_i - theta_t otherwise (Snell)
    const sweep_series& s15 = series_named(slab, "n = 1.50");
    for (size_t i = 0; i < s15.x.size(); i += 7) {
        double ti = s15.x[i] * M_PI / 180, tt = std::asin(std::sin(ti) / 1.5);
        EXPECT_NEAR(s15.y[i], (ti - tt) * 180 / M_PI, 2e-3) << s15.x[i];
    }
    // a sphere bends twice: the single interface misses by theta_i - theta_t as well
    const sweep_series& p15 = series_named(sphere, "n = 1.50");
    for (size_t i = 0; i < p15.x.size(); i += 9) {
        double ti = std::asin(p15.x[i]), tt = std::asin(p15.x[i] / 1.5);
        EXPECT_NEAR(p15.y[i], (ti - tt) * 180 / M_PI, 2e-3) << p15.x[i];
    }
}

TEST(sweep, parallax_exact_at_the_centre_of_an_environment_at_infinity) {
    sweep_result r = run_quick(sweep_kind::parallax);
    EXPECT_EQ(r.non_finite, 0);
    const sweep_chart& angle = chart_named(r, "angle_error");
    const sweep_series &far = series_named(angle, "max, room at infinity (half-size 1e6)"),
                       &near = series_named(angle, "mean, room half-size 1");
    EXPECT_LT(far.y[0], 1e-3);
    EXPECT_GT(near.y[0], 0.1);  // a room of finite size: not exact even at the centre
    for (size_t i = 1; i < near.y.size(); ++i) EXPECT_GT(near.y[i], near.y[i - 1]) << near.x[i];
}

TEST(sweep, command_writes_every_sweep_or_nothing) {
    testing::temp_dir dir;
    auto run = testing::run_iblab({"sweep", "all", "--quick", "-o", dir.file("sweeps")}, dir);
    ASSERT_EQ(run.status, 0) << run.err;
    namespace fs = std::filesystem;
    EXPECT_TRUE(fs::exists(dir.file("sweeps/summary.txt")));
    for (const char* name : sweep_kind_names) {
        const std::string folder = dir.file("sweeps/") + name + "/";
        std::ifstream in(folder + "results.json");
        ASSERT_TRUE(in) << name;
        nlohmann::json j = nlohmann::json::parse(in);
        EXPECT_EQ(j["non_finite"], 0) << name;
        EXPECT_TRUE(fs::file_size(folder + "summary.txt") > 100) << name;
        for (const auto& chart : j["charts"])
            for (const char* ext : {".svg", ".png"})
                EXPECT_TRUE(fs::exists(folder + chart["name"].get<std::string>() + ext))
                    << name << " " << chart["name"];
        // every number written is finite: nlohmann writes a NaN or an Inf as null
        std::ifstream again(folder + "results.json");
        std::string text((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>());
        size_t nulls = 0;
        for (size_t at = text.find("null"); at != std::string::npos; at = text.find("null", at + 1)) ++nulls;
        size_t never = 0;  // crossings that never happen are the only nulls
        for (const auto& c : j["crossings"]) never += c["first_exceeds_at"].is_null() ? 1 : 0;
        for (const auto& [key, value] : j["details"].items()) never += value.is_null() ? 1 : 0;
        EXPECT_EQ(nulls, never) << name;
    }
    // an unknown sweep: non-zero exit, nothing written, no temporary left
    auto bad = testing::run_iblab({"sweep", "nonsense", "-o", dir.file("bad")}, dir);
    EXPECT_NE(bad.status, 0);
    EXPECT_FALSE(fs::exists(dir.file("bad")));
    for (const auto& e : fs::directory_iterator(dir.path))
        EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace iblab
