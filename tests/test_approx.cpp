// The approximate renderer on scenes with known answers: what each trick gets exactly right.
#include <gtest/gtest.h>

#include <set>

#include "approx/approx_render.h"
#include "renderer/fresnel.h"
#include "renderer/render.h"
#include "tests/test_scenes.h"

namespace iblab {
namespace {

camera sphere_camera() {
    return look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 16 * pi / 180);
}

image approx_of(material m, envmap env, approx_options options = {}, bool smooth = true) {
    scene s = testing::make_scene({testing::make_sphere({0, 0, 0}, 1, 48, 24, smooth, 0)}, {m},
                                  std::move(env), sphere_camera(), 12, 12);
    bvh accel(s);
    return render_approx(s, accel, options).beauty;
}

TEST(approx, furnace_every_material_is_exact) {
    // In a constant environment of 1: Lambertian albedo (E = pi, AO = 1 on a convex, flat-shaded
    // sphere: with smooth normals the facets themselves occlude a sliver of the hemisphere),
    // a mirror its reflectance, glass mix(1, 1, F) = 1, glossy metal its reflectance.
    for (auto ao : {ao_source::vertex, ao_source::pixel, ao_source::none}) {
        approx_options o;
        o.ao = ao;
        o.ao_rays = 64;
        for (float v :
             approx_of(testing::lambertian(vec3(0.6f)), constant_envmap(vec3(1), 64, 32), o, false).data)
            ASSERT_NEAR(v, 0.6f, 2e-4f);
    }
    for (float v : approx_of(testing::mirror(vec3(0.9f)), constant_envmap(vec3(1))).data)
        ASSERT_NEAR(v, 0.9f, 1e-6f);
    for (auto fresnel : {fresnel_model::schlick, fresnel_model::exact}) {
        approx_options o;
        o.fresnel = fresnel;
        for (float v : approx_of(testing::glass(1.5f, 20), constant_envmap(vec3(1)), o).data)
            ASSERT_NEAR(v, 1, 1e-5f);
    }
    for (float v : approx_of(testing::glossy(vec3(0.8f), 0.5f), constant_envmap(vec3(1))).data)
        ASSERT_NEAR(v, 0.8f, 1e-4f);
}

TEST(approx, ao_plus_reflect_adds_the_fresnel_weighted_reflection_map) {
    // In a constant environment of 1: albedo + F(n.v), F of IOR 1.5 (0.04 head on), rising to the rim.
    approx_options o;
    o.ao = ao_source::none;
    o.shading = lambertian_shading::ao_reflect;
    image img = approx_of(testing::lambertian(vec3(0.6f)), constant_envmap(vec3(1), 64, 32), o, false);
    EXPECT_NEAR(img.at(6, 6, 0), 0.64f, 2e-3f);
    for (float v : img.data) ASSERT_GE(v, 0.64f - 1e-4f);
    // the sphere fills the film, its edge seen at about 35 degrees: power 1 makes F grow visibly
    o.fresnel_power = 1;
    img = approx_of(testing::lambertian(vec3(0.6f)), constant_envmap(vec3(1), 64, 32), o, false);
    EXPECT_GT(img.at(0, 0, 1), 0.75f);
    EXPECT_LT(img.at(0, 0, 1), 0.95f);
}

TEST(approx, sh9_irradiance_is_exact_for_a_linear_environment) {
    // L = 1 + 0.5 w.y: E(n) = pi (1 + n.y / 3), held exactly by the 9 terms and the map alike.
    envmap env = testing::linear_envmap(1, 0.5f);
    scene s = testing::make_scene({testing::make_sphere({0, 0, 0}, 1, 96, 48, true, 0)},
                                  {testing::lambertian(vec3(0.5f))}, env, sphere_camera(), 12, 12);
    bvh accel(s);
    // the renderer's normal layer at one sample with the same seed: the very camera rays and normals
    render_options gt;
    gt.spp = 1;
    gt.quiet = true;
    gt.aovs = {aov_kind::normal};
    image normal = render(s, accel, gt).layers[0].second;
    for (auto source : {irradiance_source::sh9, irradiance_source::map}) {
        approx_options o;
        o.ao = ao_source::none;
        o.irradiance = source;
        image img = render_approx(s, accel, o).beauty;
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x)
                ASSERT_NEAR(img.at(x, y, 0), 0.5f * (1 + normal.at(x, y, 1) / 3), 2e-3f) << x << ", " << y;
    }
}

TEST(approx, glsl_refract_semantics) {
    vec3 n{0, 1, 0};
    float s45 = std::sqrt(0.5f);
    vec3 i{s45, -s45, 0};  // 45 degrees, travelling down
    vec3 t = glsl_refract(i, n, 1 / 1.5f);
    EXPECT_NEAR(length(t), 1, 1e-6);
    EXPECT_NEAR(t.x, s45 / 1.5f, 1e-6);  // Snell: sin t = eta sin i
    EXPECT_LT(t.y, 0);
    // from the denser side past the critical angle: the zero vector
    vec3 z = glsl_refract(i, n, 1.5f);
    EXPECT_TRUE(is_black(z));
}

}  // namespace
}  // namespace iblab

namespace iblab {
namespace {

TEST(approx, toon_shading_uses_its_ramps) {
    // Under a light from +Y (the linear map's dominant direction) a white sphere shows the
    // diffuse ramp's few levels, brightest on top, with a dark outline where n.v is small.
    scene s = testing::make_scene({testing::make_sphere({0, 0, 0}, 1, 96, 48, true, 0)},
                                  {testing::lambertian(vec3(1))}, testing::linear_envmap(1, 0.5f),
                                  look_at({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 45 * pi / 180), 32, 32);
    bvh accel(s);
    approx_options o;
    o.style = shading_style::toon;
    o.spp = 1;
    image img = render_approx(s, accel, o).beauty;
    std::set<float> sphere_levels;
    float top = img.at(16, 8, 0), bottom = img.at(16, 23, 0);
    EXPECT_GT(top, bottom);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            float dx = (float(x) + 0.5f - 16) / 16, dy = (float(y) + 0.5f - 16) / 16;
            if (dx * dx + dy * dy < 0.5f) sphere_levels.insert(img.at(x, y, 0));
        }
    // diffuse 0.25, 0.6, 1, plus the specular highlight: a handful of levels, not a gradient
    EXPECT_LE(sphere_levels.size(), 6u);
    EXPECT_TRUE(sphere_levels.count(1.0f) || sphere_levels.count(2.0f));
    EXPECT_FLOAT_EQ(ramp(o.toon.edge, 0.05f), 0);
    EXPECT_FLOAT_EQ(ramp(o.toon.diffuse, 0.99f), 1);
}

}  // namespace
}  // namespace iblab

namespace iblab {
namespace {

double mean_abs_difference(const image& a, const image& b) {
    double sum = 0;
    for (size_t i = 0; i < a.data.size(); ++i) sum += std::abs(double(a.data[i]) - double(b.data[i]));
    return sum / double(a.data.size());
}

TEST(approx, vertex_evaluation_converges_to_pixel_evaluation) {
    // Interpolating the vertex shader's vectors is exact in a furnace, close to per-pixel
    // evaluation on a fine mesh and visibly off on a coarse one.
    approx_options vertex;
    vertex.eval = evaluation::vertex;
    for (float v : approx_of(testing::glass(1.5f, 20), constant_envmap(vec3(1)), vertex).data)
        ASSERT_NEAR(v, 1, 1e-5f);
    for (float v : approx_of(testing::mirror(vec3(0.9f)), constant_envmap(vec3(1)), vertex).data)
        ASSERT_NEAR(v, 0.9f, 1e-5f);
    double difference[2];
    int k = 0;
    for (int segments : {256, 12}) {
        scene s = testing::make_scene({testing::make_sphere({0, 0, 0}, 1, segments, segments / 2, true, 0)},
                                      {testing::glass(1.5f)}, testing::linear_envmap(1, 0.8f),
                                      sphere_camera(), 24, 24);
        bvh accel(s);
        image per_vertex = render_approx(s, accel, vertex).beauty;
        image per_pixel = render_approx(s, accel, approx_options{}).beauty;
        difference[k++] = mean_abs_difference(per_vertex, per_pixel);
    }
    EXPECT_LT(difference[0], 2e-3);
    EXPECT_GT(difference[1], 5 * difference[0]);
}

}  // namespace
}  // namespace iblab

namespace iblab {
namespace {

// render_frame traces each sample's camera rays in packets of 4 x 4 pixels: every pixel the
// same colour, bit for bit, as shade_pixel traces it one ray at a time, at a film size that
// leaves partial blocks, with per-pixel AO (which draws from each pixel's sampler); and so with
// filtered lookups on their grid of samples and with secondary rays traced through the scene.
TEST(approx, packet_frame_equals_shade_pixel) {
    scene s = load_scene({std::string(IBLAB_SCENES) + "/default.json", "", 37, 23});
    bvh accel(s);
    for (int variant = 0; variant < 2; ++variant) {
        approx_options o;
        o.spp = variant == 0 ? 2 : 4;
        o.ao = ao_source::pixel;
        o.ao_rays = 4;
        if (variant == 1) {
            o.lookup.filter = lookup_filter::anisotropic;
            o.secondary = secondary_rays::scene;
        }
        approx_precomputation pre = precompute_approx(s, accel, o);
        approx_frame frame = begin_frame(s, accel, o, pre);
        image beauty(37, 23, 3);
        render_frame(frame, beauty);
        for (int y = 0; y < 23; ++y)
            for (int x = 0; x < 37; ++x) {
                vec3 c = shade_pixel(frame, x, y);
                for (int k = 0; k < 3; ++k)
                    ASSERT_EQ(beauty.at(x, y, k), c[k]) << x << ", " << y << " variant " << variant;
            }
    }
}

}  // namespace
}  // namespace iblab
