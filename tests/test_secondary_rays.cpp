// Rays beyond the environment at infinity (approx_options::secondary): a mirror that sees a wall
// shaded exactly by the approximations, a glass sphere that sees a coloured floor, a glass sphere
// alone under a map, each against the ground truth's direct render, and the count of total
// internal reflections followed inside the glass.
#include <gtest/gtest.h>

#include "approx/approx_render.h"
#include "core/image.h"
#include "renderer/render.h"
#include "tests/temp_files.h"
#include "tests/test_scenes.h"

namespace iblab {
namespace {

using testing::measured_scene;

measured_scene with_truth(scene s, int spp) {
    return testing::with_truth(std::move(s), spp, integrator_type::direct);
}

double relmse_on(const measured_scene& m, const approx_options& o, int material) {
    return testing::approx_relmse(m, o, material);
}

TEST(secondary_rays, a_mirror_traced_one_bounce_sees_the_wall_the_environment_does_not) {
    // A mirror sphere before a wall far behind it, under L = 1: where the sphere reflects the wall
    // the truth is the wall's albedo (E = pi but for the sphere's own small solid angle), which SH9
    // (exact for a constant) and no AO give exactly; the environment at infinity gives 1 there.
    scene s =
        testing::make_scene({testing::make_sphere({0, 0, 0}, 0.5f, 96, 48, true, 0),
                             testing::make_quad({0, 0, -4}, {0, 0, 1}, 14, 1)},
                            {testing::mirror(), testing::lambertian({0.8f, 0.3f, 0.1f})},
                            constant_envmap(vec3(1)), look_at({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 0.6f), 64, 64);
    measured_scene m = with_truth(std::move(s), 256);
    approx_options o;
    o.spp = 16;  // the wall's edge in the sphere, sampled finely enough (at 4 spp: 3e-3)
    o.ao = ao_source::none;
    double at_infinity = relmse_on(m, o, 0);
    o.secondary = secondary_rays::scene;
    double traced = relmse_on(m, o, 0);
    EXPECT_GT(at_infinity, 0.05) << at_infinity << " " << traced;
    EXPECT_LT(traced, 1e-3);  // the sphere's solid angle seen from the wall, and the reference's noise
    EXPECT_LT(traced, at_infinity / 50);
}

TEST(secondary_rays, glass_traced_through_the_scene_sees_the_floor_and_counts_internal_reflections) {
    // A glass sphere (IOR 1.5) on a red floor under L = 1: one refraction looks up the constant
    // map, the traced chain finds the floor through the glass (and the floor's own reflection)
    scene s = testing::make_scene({testing::make_sphere({0, 0.5f, 0}, 0.5f, 128, 64, true, 0),
                                   testing::make_quad({0, 0, 0}, {0, 1, 0}, 20, 1)},
                                  {testing::glass(1.5f, 0), testing::lambertian({0.7f, 0.1f, 0.1f})},
                                  constant_envmap(vec3(1)),
                                  look_at({0, 1.6f, 2.2f}, {0, 0.45f, 0}, {0, 1, 0}, 0.7f), 64, 64);
    measured_scene m = with_truth(std::move(s), 512);
    approx_options o;
    o.spp = 4;
    o.ao = ao_source::none;
    o.fresnel = fresnel_model::exact;
    double one_refraction = relmse_on(m, o, 0);
    o.secondary = secondary_rays::object;  // the glass alone: still the constant map
    double own_object = relmse_on(m, o, 0);
    o.secondary = secondary_rays::scene;
    double traced = relmse_on(m, o, 0);
    EXPECT_LT(traced, one_refraction / 5) << one_refraction << " " << own_object;
    EXPECT_GT(own_object, traced * 3);
    // rays that meet the sphere's far side beyond the critical angle reflect inside
    approx_precomputation pre = precompute_approx(m.s, *m.accel, o);
    std::vector<lookup_counts> counts = count_lookups(begin_frame(m.s, *m.accel, o, pre));
    EXPECT_GT(counts[0].internal_reflections, 0u);
    EXPECT_GT(counts[0].rays, 2 * counts[0].samples);  // in, out and the reflection at least
    EXPECT_EQ(counts[1].internal_reflections, 0u);
}

TEST(secondary_rays, glass_through_its_own_back_faces_sees_the_map_as_the_truth_does) {
    // A glass sphere alone under a real map: the two interfaces bend the view where one refraction
    // does not; refracting out through the back face is what the truth's direct render sees
    testing::temp_dir dir;
    std::string map = (dir.path / "sunrise.exr").string();
    testing::write_small_sunrise(map);
    scene s = testing::make_scene({testing::make_sphere({0, 0, 0}, 0.5f, 128, 64, true, 0)},
                                  {testing::glass(1.5f, 0)}, load_envmap(map),
                                  look_at({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 0.6f), 64, 64);
    measured_scene m = with_truth(std::move(s), 512);
    approx_options o;
    o.spp = 4;
    o.fresnel = fresnel_model::exact;
    double one_refraction = relmse_on(m, o, 0);
    o.secondary = secondary_rays::object;
    double own_object = relmse_on(m, o, 0);
    o.secondary = secondary_rays::scene;
    double traced = relmse_on(m, o, 0);
    // (what is left: the light that reflects inside before it leaves, which the chain drops)
    EXPECT_LT(own_object, one_refraction / 3) << one_refraction << " " << own_object;
    EXPECT_NEAR(traced, own_object, 0.02 * own_object + 1e-6);  // nothing else to meet
}

TEST(secondary_rays, a_glass_slab_seen_head_on_passes_what_both_interfaces_let_through) {
    // Two parallel faces of one glass mesh under L = 1, seen along their normal: one refraction
    // gives F + (1 - F) = 1; through both interfaces F + (1 - F)^2 (the light reflected inside
    // dropped), F = ((1 - 1.5) / (1 + 1.5))^2 = 0.04 at normal incidence, Schlick's and exact alike
    mesh slab = testing::make_quad({0, 0, 0.1f}, {0, 0, 1}, 4, 0),
         back = testing::make_quad({0, 0, -0.1f}, {0, 0, -1}, 4, 0);
    for (auto t : back.triangles) slab.triangles.push_back({t[0] + 4, t[1] + 4, t[2] + 4});
    slab.positions.insert(slab.positions.end(), back.positions.begin(), back.positions.end());
    scene s = testing::make_scene({slab}, {testing::glass(1.5f, 0)}, constant_envmap(vec3(1)),
                                  look_at({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 0.05f), 9, 9);
    bvh accel(s);
    const double f = 0.04;
    for (fresnel_model model : {fresnel_model::schlick, fresnel_model::exact})
        for (secondary_rays secondary :
             {secondary_rays::environment, secondary_rays::object, secondary_rays::scene}) {
            approx_options o;
            o.fresnel = model;
            o.secondary = secondary;
            image img = render_approx(s, accel, o).beauty;
            double expected = secondary == secondary_rays::environment ? 1 : f + (1 - f) * (1 - f);
            EXPECT_NEAR(img.at(4, 4, 1), expected, 2e-4) << to_string(model) << " " << to_string(secondary);
        }
}

}  // namespace
}  // namespace iblab
