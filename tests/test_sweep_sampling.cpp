// The sampling sweep: the ground truth's variance with and without environment importance
// sampling and MIS as the sun shrinks at a fixed energy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "renderer/render.h"
#include "sweep/sweep.h"
#include "test_sweep.h"

namespace iblab {
namespace {

TEST(sweep, sampling_variance_grows_without_env_sampling_and_mis_stays_bounded) {
    EXPECT_EQ(render_options().light, light_sampling::mis);  // the default stays MIS
    EXPECT_EQ(parse_enum<light_sampling>("bsdf", "--light-sampling"), light_sampling::bsdf);
    sweep_result r = run_quick(sweep_kind::sampling);
    EXPECT_EQ(r.non_finite, 0);
    const sweep_chart& v = chart_named(r, "variance_per_sample");
    const sweep_series &mis = series_named(v, "mis"), &bsdf = series_named(v, "bsdf"),
                       &env = series_named(v, "env");
    ASSERT_GE(bsdf.y.size(), 4u);
    // without environment importance sampling the variance grows at every step the sun shrinks
    for (size_t i = 1; i < bsdf.y.size(); ++i) {
        EXPECT_LT(bsdf.x[i], bsdf.x[i - 1]);
        EXPECT_GT(bsdf.y[i], 1.5 * bsdf.y[i - 1]) << bsdf.x[i];
    }
    EXPECT_GT(bsdf.y.back(), 100 * bsdf.y.front());
    // and, once the sun is small, as 1 / its solid angle (the second moment of L / pdf over a
    // disk of radiance E / omega under a cosine pdf is E^2 cos / (pi omega))
    const nlohmann::json& suns = r.details["suns"];
    const size_t n = suns.size();
    double omega_ratio =
        suns[n - 2]["solid_angle_sr"].get<double>() / suns[n - 1]["solid_angle_sr"].get<double>();
    double variance_ratio = bsdf.y[n - 1] / bsdf.y[n - 2];
    EXPECT_GT(variance_ratio, omega_ratio / 3);
    EXPECT_LT(variance_ratio, omega_ratio * 3);
    // with the environment sample, alone or in MIS, it stays bounded
    for (const sweep_series* s : {&mis, &env}) {
        auto [lo, hi] = std::minmax_element(s->y.begin(), s->y.end());
        EXPECT_LT(*hi / *lo, 2) << s->label;
        EXPECT_LT(s->y.back(), bsdf.y.back() / 1000) << s->label;
    }
    // every estimator has the same mean: no pairwise z-test beyond 4 standard errors
    for (const sweep_series& z : chart_named(r, "mean_agreement").series)
        for (size_t i = 0; i < z.y.size(); ++i) EXPECT_LT(std::abs(z.y[i]), 4) << z.label << " at " << z.x[i];
    // the fireflies are BSDF sampling's
    const sweep_chart& f = chart_named(r, "fireflies");
    EXPECT_GT(peak(series_named(f, "bsdf")).y, 0.01);
    EXPECT_LT(peak(series_named(f, "mis")).y, 0.002);
    EXPECT_LT(peak(series_named(f, "env")).y, 0.002);
    // the same energy at every radius: radiance x solid angle is the sweep's constant
    const double e = r.details["sun_irradiance"];
    for (const auto& sun : suns)
        EXPECT_NEAR(sun["radiance_over_map_mean"].get<double>() * sun["solid_angle_sr"].get<double>(),
                    suns[0]["radiance_over_map_mean"].get<double>() * suns[0]["solid_angle_sr"].get<double>(),
                    1e-9 * e);
}

}  // namespace
}  // namespace iblab
