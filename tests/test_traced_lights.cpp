// The map's dominant light cut out and lit with a ray-traced shadow (approx_options::traced_lights):
// the cut conserves the map's flux and finds no light in a sky whose bright part is wide, and a
// floor under a sun and a shadowing board is lit as the truth lights it.
#include <gtest/gtest.h>

#include "approx/approx_render.h"
#include "approx/dominant_light.h"
#include "tests/test_scenes.h"

namespace iblab {
namespace {

double flux(const envmap& env) {
    double sum = 0;
    for (int t = 0; t < env.texel_count(); ++t)
        sum += double(env.texels[size_t(t)].y) * texel_solid_angle(env, t);
    return sum;
}

// A dim sky above the horizon and a 2 x 2 texel sun of 1000 at the map's row 8, columns 40 and 41.
envmap sky_with_sun() {
    envmap env = constant_envmap(vec3(0), 64, 32);
    for (int t = 0; t < 64 * 16; ++t) env.texels[size_t(t)] = vec3(0.5f);
    for (int row : {8, 9})
        for (int col : {40, 41}) env.texels[size_t(row * 64 + col)] = vec3(1000, 900, 800);
    return env;
}

TEST(traced_lights, the_dominant_light_is_cut_out_with_the_maps_flux_kept) {
    envmap env = sky_with_sun();
    light_split split = split_dominant_light(env);
    ASSERT_TRUE(split.light.found);
    EXPECT_EQ(split.light.texels, 4);
    // what is cut off plus what is left is the map
    double e_cut = 0;
    for (int t = 0; t < env.texel_count(); ++t)
        e_cut += double(env.texels[size_t(t)].y - split.rest.texels[size_t(t)].y) * texel_solid_angle(env, t);
    EXPECT_NEAR(split.light.irradiance.y, e_cut, 1e-4 * e_cut);
    EXPECT_NEAR(flux(split.rest) + e_cut, flux(env), 1e-6 * flux(env));
    // the sun's texels at a tenth of its luminance, their colour kept; the sky untouched
    vec3 clamped = split.rest.texels[size_t(8 * 64 + 40)];
    float lum = 0.2126f * 1000 + 0.7152f * 900 + 0.0722f * 800;
    EXPECT_NEAR(0.2126f * clamped.x + 0.7152f * clamped.y + 0.0722f * clamped.z, lum / 10, 1e-2f);
    EXPECT_NEAR(clamped.x / clamped.z, 1000.0f / 800, 1e-4f);
    EXPECT_EQ(split.rest.texels[0].y, 0.5f);
    // towards the block's centre: theta = pi 9 / 32, phi = 2 pi (41 / 64 - 1/2)
    float theta = pi * 9 / 32, phi = 2 * pi * (41.0f / 64 - 0.5f);
    vec3 expected{std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
    EXPECT_GT(dot(split.light.direction, expected), 0.9995f);
    // a sky whose bright half is wide has none
    envmap wide = constant_envmap(vec3(0.1f), 64, 32);
    for (int t = 0; t < 64 * 8; ++t) wide.texels[size_t(t)] = vec3(5);
    EXPECT_FALSE(split_dominant_light(wide).light.found);
}

TEST(traced_lights, a_floor_under_a_sun_and_a_board_is_lit_and_shadowed_as_the_truth) {
    // AO times the map's irradiance cannot put the board's sharp shadow where the sun casts it
    envmap env = sky_with_sun();
    scene s = testing::make_scene({testing::make_quad({0, 0, 0}, {0, 1, 0}, 6, 0),
                                   testing::make_quad({0, 0.8f, 0}, {0, -1, 0}, 0.8f, 1)},
                                  {testing::lambertian(vec3(0.6f)), testing::lambertian(vec3(0.3f))}, env,
                                  look_at({0, 4, 3}, {0, 0, 0}, {0, 1, 0}, 0.8f), 64, 64);
    testing::measured_scene m = testing::with_truth(std::move(s), 256, integrator_type::direct);
    approx_options o;
    o.spp = 4;
    o.ao = ao_source::none;
    double untraced = testing::approx_relmse(m, o, 0);
    o.traced_lights = true;
    double traced = testing::approx_relmse(m, o, 0);
    EXPECT_LT(traced, untraced / 5) << untraced << " " << traced;
}

}  // namespace
}  // namespace iblab
