// Analytic scenes that must render to known values: furnaces in a constant environment, a
// Lambertian sphere under a linear environment, and ambient occlusion under a sphere.
#include <gtest/gtest.h>

#include "renderer/bvh.h"
#include "renderer/fresnel.h"
#include "renderer/render.h"
#include "tests/test_scenes.h"

namespace iblab {
namespace {

using testing::make_scene;
using testing::make_sphere;

// A camera at distance 4 from a unit sphere at the origin, with a field of view so narrow
// that every pixel sees the sphere.
camera sphere_camera() {
    return look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 16 * pi / 180);
}

render_result render_scene(const scene& s, int spp, std::vector<aov_kind> aovs,
                           integrator_type integrator = integrator_type::path) {
    bvh accel(s);
    render_options options;
    options.spp = spp;
    options.quiet = true;
    options.integrator = integrator;
    options.aovs = std::move(aovs);
    options.seed = 7;
    return render(s, accel, options);
}

const image& layer(const render_result& r, aov_kind kind) {
    for (const auto& [k, img] : r.layers)
        if (k == kind) return img;
    throw std::runtime_error("missing layer");
}

// Every pixel's value against its expectation, by the pixel's own standard error: the image
// mean within 3 standard errors, no pixel beyond 5, and at most 1% of pixels beyond 3 (as
// for Gaussian noise, where 0.27% would be).
void expect_within_noise(const image& value, const image& variance,
                         const std::function<float(int, int, int)>& expected) {
    double sum_diff = 0, sum_var = 0;
    int beyond_3 = 0, count = 0;
    for (int y = 0; y < value.height; ++y)
        for (int x = 0; x < value.width; ++x)
            for (int c = 0; c < value.channels; ++c) {
                double d = double(value.at(x, y, c)) - double(expected(x, y, c));
                double se = std::sqrt(double(variance.at(x, y, c)));
                ASSERT_LE(std::abs(d), 5 * se + 1e-6)
                    << "pixel (" << x << ", " << y << ") channel " << c << " value " << value.at(x, y, c)
                    << " expected " << expected(x, y, c);
                beyond_3 += std::abs(d) > 3 * se + 1e-6;
                sum_diff += d;
                sum_var += se * se;
                ++count;
            }
    EXPECT_LE(beyond_3, std::max(1, count / 100)) << "pixels beyond 3 standard errors";
    double mean_diff = sum_diff / count, mean_se = std::sqrt(sum_var) / count;
    EXPECT_LE(std::abs(mean_diff), 3 * mean_se + 1e-6)
        << "image mean off by " << mean_diff << ", standard error " << mean_se;
}

// For a layer without its own variance: pixels are independent estimates of the same value,
// so their spread gives the standard error of the mean.
void expect_constant_within_noise(const image& value, double expected) {
    double sum = 0, sum2 = 0;
    size_t n = value.data.size();
    for (float v : value.data) {
        sum += double(v);
        sum2 += double(v) * double(v);
    }
    double mean = sum / double(n), sd = std::sqrt(std::max(0.0, sum2 / double(n) - mean * mean));
    EXPECT_NEAR(mean, expected, 4 * sd / std::sqrt(double(n)) + 1e-6) << "pixel spread " << sd;
    for (float v : value.data) ASSERT_NEAR(double(v), expected, 6 * sd + 1e-6);
}

TEST(furnace, lambertian_sphere_renders_its_albedo) {
    for (float rho : {0.2f, 0.5f, 0.9f}) {
        scene s = make_scene({make_sphere({0, 0, 0}, 1, 48, 24, false, 0)}, {testing::lambertian(vec3(rho))},
                             constant_envmap(vec3(1)), sphere_camera(), 16, 16);
        for (integrator_type integrator : {integrator_type::path, integrator_type::direct}) {
            render_result r = render_scene(s, 256, {aov_kind::variance}, integrator);
            EXPECT_EQ(r.nonfinite_samples, 0u);
            expect_within_noise(r.beauty, layer(r, aov_kind::variance), [&](int, int, int) { return rho; });
        }
    }
}

TEST(furnace, mirror_sphere_renders_exactly_one) {
    scene s = make_scene({make_sphere({0, 0, 0}, 1, 48, 24, true, 0)}, {testing::mirror()},
                         constant_envmap(vec3(1)), sphere_camera(), 16, 16);
    render_result r = render_scene(s, 16, {});
    for (float v : r.beauty.data) ASSERT_NEAR(v, 1.0f, 1e-5f);
}

TEST(furnace, glass_sphere_renders_one) {
    for (bool smooth : {false, true}) {
        scene s = make_scene({make_sphere({0, 0, 0}, 1, 64, 32, smooth, 0)}, {testing::glass(1.5f)},
                             constant_envmap(vec3(1)), sphere_camera(), 16, 16);
        render_result r = render_scene(s, 256, {aov_kind::variance});
        expect_within_noise(r.beauty, layer(r, aov_kind::variance), [](int, int, int) { return 1.0f; });
    }
}

TEST(furnace, dispersive_glass_sphere_renders_one) {
    scene s = make_scene({make_sphere({0, 0, 0}, 1, 64, 32, false, 0)}, {testing::glass(1.5f, 20)},
                         constant_envmap(vec3(1)), sphere_camera(), 16, 16);
    render_result r = render_scene(s, 512, {aov_kind::variance});
    expect_within_noise(r.beauty, layer(r, aov_kind::variance), [](int, int, int) { return 1.0f; });
    // A path splits into its three channels at the sphere, and each of them sees 1 whatever
    // its way through (but for the rare one the faceted sphere traps until max_depth): the
    // variance of a pixel's mean stays under 1e-5. One channel picked at random and weighted
    // by 3 gives samples of 3 or 0, a variance of 2 per sample: 4e-3 for the mean of 512.
    for (float v : layer(r, aov_kind::variance).data) ASSERT_LT(v, 1e-5f);
}

TEST(furnace, inside_a_lambertian_sphere_lit_from_its_centre) {
    // A point light of intensity I at the centre of a closed Lambertian sphere of radius R and
    // albedo rho: every wall point gets E = I / R^2 straight from it, and sees every other wall
    // point with the same form factor, so the radiance is uniform and L = rho / pi (E + pi L):
    // L = rho E / (pi (1 - rho)). At rho = 0.8, rho^4 = 41% of it is gathered at the fifth
    // surface or later, past the first Russian roulette (at the fourth): a roulette weight of
    // 1 / sqrt(survival) instead of 1 / survival renders 0.74 for 0.95. The facets of the
    // 128 x 64 sphere move E and the form factors by about 1e-3.
    const float rho = 0.8f, radius = 2, intensity = 3;
    scene s = make_scene({make_sphere({0, 0, 0}, radius, 128, 64, true, 0)}, {testing::lambertian(vec3(rho))},
                         constant_envmap(vec3(0)), look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 60 * pi / 180),
                         16, 16);
    punctual_light lamp;
    lamp.type = punctual_light::kind::point;
    lamp.intensity = vec3(intensity);
    lamp.position = {0, 0, 0};
    s.lights = {lamp};
    const double expected = double(rho * (intensity / (radius * radius)) / (pi * (1 - rho)));
    render_result r = render_scene(s, 64, {aov_kind::variance});
    EXPECT_EQ(r.nonfinite_samples, 0u);
    double sum = 0, sum_var = 0;
    for (size_t i = 0; i < r.beauty.data.size(); ++i) {
        sum += double(r.beauty.data[i]);
        sum_var += double(layer(r, aov_kind::variance).data[i]);
    }
    double n = double(r.beauty.data.size()), mean = sum / n, se = std::sqrt(sum_var) / n;
    EXPECT_NEAR(mean, expected, 3 * se + 3e-3 * expected) << "standard error " << se;
}

TEST(furnace, irradiance_is_pi_everywhere) {
    scene s = make_scene({make_sphere({0, 0, 0}, 1, 48, 24, true, 0)}, {testing::lambertian(vec3(0.5f))},
                         constant_envmap(vec3(1)), sphere_camera(), 16, 16);
    render_result r = render_scene(s, 64, {aov_kind::irradiance, aov_kind::visible_irradiance});
    expect_constant_within_noise(layer(r, aov_kind::irradiance), pi);
    // a convex object sees the whole environment above its surface
    expect_constant_within_noise(layer(r, aov_kind::visible_irradiance), pi);
}

TEST(furnace, ao_under_a_sphere) {
    // A small patch facing +Y, a black sphere of radius 1 whose centre is 3 above it:
    // a = 1 - (r / d)^2 = 0.8889.
    scene s = make_scene(
        {testing::make_quad({0, 0, 0}, {0, 1, 0}, 0.05f, 0), make_sphere({0, 3, 0}, 1, 256, 128, false, 1)},
        {testing::lambertian(vec3(0.5f)), testing::lambertian(vec3(0))}, constant_envmap(vec3(1)),
        look_at({0, 1.5f, 1.5f}, {0, 0, 0}, {0, 1, 0}, 0.5f * pi / 180), 32, 32);
    render_result r = render_scene(s, 256, {aov_kind::ao, aov_kind::visible_irradiance});
    const image& ao = layer(r, aov_kind::ao);
    double mean = 0;
    for (float v : ao.data) mean += double(v);
    mean /= double(ao.data.size());
    double expected = 1 - 1.0 / 9, samples = double(ao.data.size()) * 256;
    double se = std::sqrt(expected * (1 - expected) / samples);
    EXPECT_NEAR(mean, expected, 4 * se) << "standard error " << se;
    // with a constant environment of 1, the visible irradiance is pi times the AO
    double visible = 0;
    for (float v : layer(r, aov_kind::visible_irradiance).data) visible += double(v);
    visible /= double(layer(r, aov_kind::visible_irradiance).data.size());
    EXPECT_NEAR(visible, double(pi) * expected, 0.01);
}

TEST(furnace, ao_distance_bounds_the_rays) {
    scene s = make_scene(
        {testing::make_quad({0, 0, 0}, {0, 1, 0}, 0.05f, 0), make_sphere({0, 3, 0}, 1, 64, 32, false, 0)},
        {testing::lambertian(vec3(0.5f))}, constant_envmap(vec3(1)),
        look_at({0, 1.5f, 1.5f}, {0, 0, 0}, {0, 1, 0}, 0.5f * pi / 180), 8, 8);
    bvh accel(s);
    render_options options;
    options.spp = 64;
    options.quiet = true;
    options.aovs = {aov_kind::ao};
    options.ao_distance = 1.5f;  // the sphere starts at 2
    render_result r = render(s, accel, options);
    for (float v : r.layers[0].second.data) ASSERT_EQ(v, 1.0f);
}

TEST(linear_environment, lambertian_sphere_renders_rho_times_one_plus_ny_over_3) {
    // L(w) = 1 + 0.5 w.y, each texel holding the exact mean of L over it (y is uniform in
    // z = cos(theta) within a lat-long row), gives E(n) = pi (1 + n.y / 3).
    envmap env = testing::linear_envmap(1, 0.5f);
    float rho = 0.6f;
    for (camera cam : {sphere_camera(), look_at({0, 4, 0.01f}, {0, 0, 0}, {0, 1, 0}, 16 * pi / 180),
                       look_at({0, -4, 0.01f}, {0, 0, 0}, {0, 1, 0}, 16 * pi / 180)}) {
        scene s = make_scene({make_sphere({0, 0, 0}, 1, 96, 48, false, 0)}, {testing::lambertian(vec3(rho))},
                             env, cam, 16, 16);
        render_result r = render_scene(s, 512, {aov_kind::normal, aov_kind::variance});
        const image& normal = layer(r, aov_kind::normal);
        expect_within_noise(r.beauty, layer(r, aov_kind::variance),
                            [&](int x, int y, int) { return rho * (1 + normal.at(x, y, 1) / 3); });
    }
}

TEST(id_layers, name_what_every_sample_hit) {
    // two spheres side by side: mesh 4 of glass (material 1), mesh 7 Lambertian (material 0)
    std::vector<mesh> meshes{testing::make_sphere({-1.2f, 0, 0}, 1, 32, 16, true, 1),
                             testing::make_sphere({1.2f, 0, 0}, 1, 32, 16, true, 0)};
    meshes[0].gltf_mesh = 4;
    meshes[1].gltf_mesh = 7;
    scene s = testing::make_scene(std::move(meshes), {testing::lambertian(vec3(0.5f)), testing::glass()},
                                  constant_envmap(vec3(1)), look_at({0, 0, 6}, {0, 0, 0}, {0, 1, 0}, pi / 4),
                                  32, 16);
    render_result r = render_scene(s, 16, {aov_kind::mesh_id, aov_kind::material_id});
    const image &mesh_id = layer(r, aov_kind::mesh_id), &material_id = layer(r, aov_kind::material_id);
    // the left sphere's centre is at pixel x = 16 - 1.2 / (6 tan(22.5 deg)) * 8 = 12.1, the right at 19.9
    EXPECT_EQ(mesh_id.at(12, 8, 0), 4);
    EXPECT_EQ(material_id.at(12, 8, 0), 1);
    EXPECT_EQ(mesh_id.at(19, 8, 0), 7);
    EXPECT_EQ(material_id.at(19, 8, 0), 0);
    EXPECT_EQ(mesh_id.at(0, 0, 0), id_background);
    EXPECT_EQ(material_id.at(31, 15, 0), id_background);
    int mixed = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 32; ++x) {
            float m = mesh_id.at(x, y, 0);
            ASSERT_TRUE(m == 4 || m == 7 || m == id_background || m == id_mixed) << m;
            mixed += m == id_mixed;
            if (m == id_mixed) {
                ASSERT_EQ(material_id.at(x, y, 0), id_mixed);  // different materials here
            }
        }
    EXPECT_GT(mixed, 10);  // the spheres' outlines
}

}  // namespace
}  // namespace iblab

namespace iblab {
namespace {

// Looking straight down at a Lambertian patch at the origin that fills the film.
scene patch_scene(vec3 albedo, envmap env) {
    return testing::make_scene({testing::make_quad({0, 0, 0}, {0, 1, 0}, 1, 0)},
                               {testing::lambertian(albedo)}, std::move(env),
                               look_at({0, 2, 0.001f}, {0, 0, 0}, {0, 1, 0}, 5 * pi / 180), 8, 8);
}

TEST(punctual_lights, directional_light_on_a_lambertian_patch) {
    // radiance = albedo / pi * E, with E = intensity * cos(incidence)
    scene s = patch_scene(vec3(0.5f), constant_envmap(vec3(0)));
    punctual_light sun;
    sun.intensity = vec3(2);
    sun.direction = normalize(vec3{1, -1, 0});  // 45 degrees
    s.lights = {sun};
    render_result r = render_scene(s, 4, {});
    for (float v : r.beauty.data) ASSERT_NEAR(v, 0.5f / pi * 2 * std::sqrt(0.5f), 1e-5f);
}

TEST(punctual_lights, point_light_falls_off_with_the_square_of_distance) {
    scene s = patch_scene(vec3(1), constant_envmap(vec3(0)));
    punctual_light lamp;
    lamp.type = punctual_light::kind::point;
    lamp.intensity = vec3(3);
    lamp.position = {0, 0.5f, 0};
    s.lights = {lamp};
    s.camera = look_at({0, 2, 0.001f}, {0, 0, 0}, {0, 1, 0}, 0.2f * pi / 180);  // the point below the lamp
    render_result r = render_scene(s, 4, {});
    for (float v : r.beauty.data) ASSERT_NEAR(v, 1 / pi * 3 / 0.25f, 1e-3f);
}

TEST(integrators, direct_follows_mirror_and_glass_chains_exactly) {
    for (material m : {testing::mirror(), testing::glass(1.5f)}) {
        scene s = make_scene({make_sphere({0, 0, 0}, 1, 48, 24, true, 0)}, {m}, constant_envmap(vec3(1)),
                             sphere_camera(), 16, 16);
        render_result r = render_scene(s, 256, {aov_kind::variance}, integrator_type::direct);
        expect_within_noise(r.beauty, layer(r, aov_kind::variance), [](int, int, int) { return 1.0f; });
    }
}

TEST(integrators, a_camera_ray_on_glass_carries_both_its_reflection_and_its_refraction) {
    // A glass half-space seen at 60 degrees under a sky of 1 above a ground of 0.25: the
    // reflection sees 1 and the refraction, compressed by 1 / 1.5^2 into the glass, sees 0.25,
    // so the pixel is F + (1 - F) 0.25 / 1.5^2. The camera ray's path splits at the glass, so
    // every sample is that value: the variance of the mean stays under 1e-6, where reflecting
    // with probability F would give samples of 1 or 0.11, 1e-3 for the mean of 64.
    envmap env = constant_envmap(vec3(1), 8, 4);
    for (size_t i = env.texels.size() / 2; i < env.texels.size(); ++i) env.texels[i] = vec3(0.25f);
    scene s = make_scene({testing::make_quad({0, 0, 0}, {0, 1, 0}, 20, 0)}, {testing::glass(1.5f)}, env,
                         look_at({0, 2, 2 * std::sqrt(3.0f)}, {0, 0, 0}, {0, 1, 0}, 0.5f * pi / 180), 16, 16);
    float reflectance = fresnel_dielectric(0.5f, 1 / 1.5f);
    float expected = reflectance + (1 - reflectance) * 0.25f / (1.5f * 1.5f);
    for (integrator_type integrator : {integrator_type::path, integrator_type::direct}) {
        render_result r = render_scene(s, 64, {aov_kind::variance}, integrator);
        for (float v : r.beauty.data) ASSERT_NEAR(v, expected, 3e-3f);
        for (float v : layer(r, aov_kind::variance).data) ASSERT_LT(v, 1e-6f);
    }
}

TEST(integrators, the_roulette_spares_paths_inside_glass) {
    // Inside glass a path's throughput is (n1 / n2)^2 = 1 / 1.5^2 of what it was outside, which
    // its way out undoes: it survives as surely as outside, where a throughput of 1 always does.
    float inside = 1 / (1.5f * 1.5f);
    EXPECT_EQ(roulette_survival(vec3(inside), inside), 1.0f);
    EXPECT_EQ(roulette_survival(vec3(1), 1), 1.0f);
    // What is left after the compression is taken out decides: a floor of albedo 0.64 seen
    // through the glass survives with sqrt(0.64), as it would without the glass.
    EXPECT_FLOAT_EQ(roulette_survival(vec3(0.64f * inside, 0.1f, 0.2f), inside), 0.8f);
    EXPECT_FLOAT_EQ(roulette_survival(vec3(0.64f, 0.1f, 0.2f), 1), 0.8f);
    // Out of the glass again, the compression undone: as if it had never been in.
    EXPECT_FLOAT_EQ(roulette_survival(vec3(0.25f), inside * 1.5f * 1.5f), 0.5f);
}

TEST(integrators, interreflection_is_what_path_adds_to_direct) {
    // A Lambertian sphere resting on a Lambertian floor: near the contact the floor sees the
    // sphere, which is dark to `direct` but lit to `path`.
    scene s = make_scene(
        {testing::make_quad({0, 0, 0}, {0, 1, 0}, 20, 0), make_sphere({0, 1, 0}, 1, 64, 32, true, 0)},
        {testing::lambertian(vec3(0.8f))}, constant_envmap(vec3(1)),
        look_at({0, 0.3f, 3}, {0, 0.3f, 0}, {0, 1, 0}, 30 * pi / 180), 16, 16);
    render_result path = render_scene(s, 64, {}, integrator_type::path);
    render_result direct =
        render_scene(s, 64, {aov_kind::visible_irradiance, aov_kind::irradiance}, integrator_type::direct);
    double sum_path = 0, sum_direct = 0;
    for (size_t i = 0; i < path.beauty.data.size(); ++i) {
        sum_path += double(path.beauty.data[i]);
        sum_direct += double(direct.beauty.data[i]);
    }
    EXPECT_GT(sum_path, 1.1 * sum_direct);
    // For a Lambertian surface the direct image is albedo / pi times the visible irradiance.
    const image& visible = layer(direct, aov_kind::visible_irradiance);
    double sum_visible = 0;
    for (float v : visible.data) sum_visible += double(v);
    EXPECT_NEAR(sum_direct, 0.8 / double(pi) * sum_visible, 0.03 * sum_direct);
}

}  // namespace
}  // namespace iblab
