// The sweeps' shared parts and the Fresnel sweep.
#include "test_sweep.h"

#include <gtest/gtest.h>

#include <cmath>

#include "approx/fresnel_schlick.h"
#include "renderer/fresnel.h"
#include "sweep/sweep.h"

namespace iblab {
namespace {

TEST(sweep, first_crossing_interpolates_and_says_never) {
    std::vector<double> x{0, 1, 2, 3}, y{0, 0.02, 0.08, 0.01};
    ASSERT_TRUE(first_crossing(x, y, 0.05));
    EXPECT_NEAR(*first_crossing(x, y, 0.05), 1.5, 1e-12);
    EXPECT_FALSE(first_crossing(x, y, 0.1));
    EXPECT_EQ(*first_crossing(x, y, -1), 0);
    EXPECT_EQ(crossing_text(std::nullopt, "degrees"), "never");
    EXPECT_EQ(crossing_text(71.26, "degrees"), "past 71.3 degrees");
}

TEST(sweep, non_finite_values_are_counted) {
    sweep_result r;
    r.charts.push_back({"c", "", "", "", false, false, {{"a", {0, 1}, {NAN, 2}}}, {INFINITY}, ""});
    r.details = {{"x", {1.0, std::nan("")}}};
    EXPECT_EQ(count_non_finite(r), 3);
}

TEST(sweep, exact_fresnel_vanishes_without_an_interface) {
    for (double c : {0.0, 1e-9, 0.3, 1.0}) EXPECT_EQ(fresnel_dielectric(c, 1.0), 0.0) << c;
    // and grazing incidence on a real interface reflects everything
    EXPECT_EQ(fresnel_dielectric(0.0, 1 / 1.5), 1.0);
}

TEST(sweep, fresnel_shape_and_finite) {
    sweep_result r = run_quick(sweep_kind::fresnel);
    EXPECT_EQ(r.non_finite, 0);
    // p = 10 is worse than p = 5 at grazing angles for n = 1.5, outside-in
    const sweep_chart& abs = chart_named(r, "outside_abs_error_n1.5");
    const sweep_series &p5 = series_named(abs, "Schlick p = 5"), &p10 = series_named(abs, "Schlick p = 10");
    int grazing = 0;
    for (size_t i = 0; i < p5.x.size(); ++i)
        if (p5.x[i] >= 70 && p5.x[i] < 89) {
            EXPECT_GT(p10.y[i], p5.y[i]) << p5.x[i];
            ++grazing;
        }
    EXPECT_GT(grazing, 10);
    // the crossings the summary states, against an independent evaluation of the formulas
    for (const sweep_crossing& c : r.crossings) {
        if (c.condition != "outside-in, n = 1.50" || c.metric != "absolute" || c.method == "Schlick fitted")
            continue;
        double power = c.method == "Schlick p = 5" ? 5 : 10;
        auto err = [power](double deg) {
            double cs = std::cos(deg * M_PI / 180);
            return std::abs(fresnel_schlick(cs, 1 / 1.5, power) - fresnel_dielectric(cs, 1 / 1.5));
        };
        if (c.at) {
            EXPECT_LT(err(*c.at - 0.6), 0.05) << c.method;
            EXPECT_GT(err(*c.at + 0.6), 0.05) << c.method;
        } else {
            for (double deg = 0; deg < 90; deg += 0.05) ASSERT_LE(err(deg), 0.05) << c.method << " " << deg;
        }
    }
    EXPECT_NE(r.summary.find("Schlick with p = 10 exceeds 0.05 absolute error past"), std::string::npos)
        << r.summary;
    // n = 1 exactly: F = 0 for exact at every angle, grazing included
    const sweep_chart& f = chart_named(r, "outside_F_n1.5");
    EXPECT_EQ(series_named(f, "exact").y.back(), 1.0);
    EXPECT_EQ(r.details["outside_n1_max_exact"].get<double>(), 0.0);
    EXPECT_EQ(r.details["inside_n1_max_exact"].get<double>(), 0.0);
    // the critical angle is a grid point inside, marked on the chart
    const sweep_chart& in = chart_named(r, "inside_abs_error_n1.5");
    ASSERT_EQ(in.markers.size(), 1u);
    EXPECT_NEAR(in.markers[0], std::asin(1 / 1.5) * 180 / M_PI, 1e-9);
    bool has_critical = false;
    for (double x : in.series[0].x) has_critical |= x == in.markers[0];
    EXPECT_TRUE(has_critical);
}

}  // namespace
}  // namespace iblab
