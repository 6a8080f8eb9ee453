// The tessellation sweep: per-vertex against per-pixel evaluation from fine to coarse meshes.
#include <gtest/gtest.h>

#include <cmath>

#include "sweep/sweep.h"
#include "test_sweep.h"

namespace iblab {
namespace {

TEST(sweep, icosphere_is_closed_outward_and_on_the_unit_sphere) {
    for (int level : {0, 2}) {
        mesh m = icosphere(level);
        EXPECT_EQ(m.triangles.size(), size_t(20) << (2 * level));
        EXPECT_EQ(m.positions.size(), m.triangles.size() / 2 + 2);  // Euler: V - E + F = 2
        for (size_t v = 0; v < m.positions.size(); ++v) {
            EXPECT_NEAR(length(m.positions[v]), 1, 1e-6);
            for (int k = 0; k < 3; ++k) EXPECT_EQ(m.normals[v][k], m.positions[v][k]);
        }
        for (const auto& t : m.triangles) {
            vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
            EXPECT_GT(dot(cross(b - a, c - a), a + b + c), 0);
        }
    }
}

TEST(sweep, per_vertex_error_falls_as_the_mesh_gets_finer) {
    sweep_result r = run_quick(sweep_kind::tessellation);
    EXPECT_EQ(r.non_finite, 0);
    const sweep_chart& c = chart_named(r, "error_vs_triangles");
    for (const char* q : {"reflection", "refraction", "Fresnel", "AO"}) {
        // the icosphere, fine to coarse: every step coarser errs more
        const sweep_series& s = series_named(c, std::string(q) + ", sphere");
        ASSERT_GE(s.y.size(), 4u);
        for (size_t i = 1; i < s.y.size(); ++i) {
            EXPECT_LT(s.x[i], s.x[i - 1]) << q;
            EXPECT_GT(s.y[i], s.y[i - 1]) << q << " at " << s.x[i] << " triangles";
        }
        EXPECT_LT(s.y.front(), 0.05 * s.y.back()) << q;
        EXPECT_LT(s.y.front(), 0.025) << q;  // 0-ish on the finest mesh
        // the bunny, decimated: the coarsest errs more than the original
        const sweep_series& b = series_named(c, std::string(q) + ", bunny");
        for (size_t i = 1; i < b.x.size(); ++i) EXPECT_LT(b.x[i], b.x[i - 1]) << q;
        EXPECT_GT(b.y.back(), 1.5 * b.y.front()) << q;
    }
    // a convex object occludes nothing: its per-vertex AO is exactly 1, and the per-pixel AO
    // (rays about the shading normal, cut by the flat triangle) approaches it
    EXPECT_EQ(r.details["sphere_vertex_ao_min"].get<double>(), 1.0);
    EXPECT_LT(series_named(c, "AO, sphere").y.front(), 1e-3);
    // the per-pixel AO's noise is below the bunny's coarse per-vertex AO error
    const sweep_series &noise = series_named(c, "AO noise floor (per-pixel rays), bunny"),
                       &ao = series_named(c, "AO, bunny");
    EXPECT_GT(ao.y.back(), 2 * noise.y.back());
    // the crossings bracket the threshold on the curves they come from
    for (const sweep_crossing& x : r.crossings) {
        if (!x.at) continue;
        const sweep_series& s = series_named(c, x.method + ", " + x.condition);
        if (*x.at >= s.x.front()) {
            EXPECT_GT(s.y.front(), x.threshold) << x.method << " " << x.condition;
            continue;
        }
        for (size_t i = 1; i < s.x.size(); ++i)
            if (s.x[i] <= *x.at && *x.at < s.x[i - 1]) {
                EXPECT_LE(s.y[i - 1], x.threshold) << x.method << " " << x.condition;
                EXPECT_GT(s.y[i], x.threshold) << x.method << " " << x.condition;
            }
    }
    EXPECT_NE(r.summary.find("per-vertex AO is exactly 1"), std::string::npos) << r.summary;
}

}  // namespace
}  // namespace iblab
