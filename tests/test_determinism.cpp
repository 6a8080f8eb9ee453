// The image is bit-identical for a seed whatever the thread count; and the sampler's first
// draws are the (0,2)-sequence they are meant to be.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <vector>

#include "renderer/bvh.h"
#include "renderer/render.h"

namespace iblab {
namespace {

scene default_scene_64x48() {
    scene_request request;
    request.path = std::string(IBLAB_SCENES) + "/default.json";
    request.width = 64;
    request.height = 48;
    return load_scene(request);
}

render_result render_default(int threads, uint64_t seed) {
    scene s = default_scene_64x48();
    bvh accel(s);
    render_options options;
    options.spp = 4;
    options.threads = threads;
    options.seed = seed;
    options.quiet = true;
    options.aovs = {aov_kind::albedo,  aov_kind::normal,     aov_kind::depth,
                    aov_kind::ao,      aov_kind::irradiance, aov_kind::visible_irradiance,
                    aov_kind::variance};
    return render(s, accel, options);
}

bool same_bits(const image& a, const image& b) {
    return a.data.size() == b.data.size() &&
           std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)) == 0;
}

TEST(determinism, one_and_two_threads_give_the_same_bits) {
    render_result one = render_default(1, 3), two = render_default(2, 3);
    EXPECT_TRUE(same_bits(one.beauty, two.beauty));
    ASSERT_EQ(one.layers.size(), two.layers.size());
    for (size_t i = 0; i < one.layers.size(); ++i)
        EXPECT_TRUE(same_bits(one.layers[i].second, two.layers[i].second)) << to_string(one.layers[i].first);
    EXPECT_EQ(one.rays, two.rays);
    // and another seed gives another image
    EXPECT_FALSE(same_bits(one.beauty, render_default(2, 4).beauty));
}

TEST(determinism, packets_of_paths_trace_what_single_paths_trace) {
    scene s = default_scene_64x48();
    bvh accel(s);
    env_sampler env(s.env);
    render_context ctx{s, accel, env};
    auto same = [](vec3 a, vec3 b) { return std::memcmp(&a, &b, sizeof(vec3)) == 0; };
    // every integrator and light strategy: they make different shadow tests at each bounce
    for (integrator_type integrator : {integrator_type::path, integrator_type::direct})
        for (light_sampling light : {light_sampling::mis, light_sampling::bsdf, light_sampling::env})
            for (uint32_t pass = 0; pass < 2; ++pass)
                for (int y0 = 0; y0 < 48; y0 += 4)
                    for (int x0 = 0; x0 < 64; x0 += 4) {
                        // a whole block, and a block's first row alone (a packet with idle lanes)
                        for (int rows : {4, 1}) {
                            trace_options options;
                            options.integrator = integrator;
                            options.light = light;
                            options.ao = options.irradiance = options.visible_irradiance = true;
                            std::vector<sampler> beauty, aov;
                            std::vector<camera_sample> samples;
                            std::vector<sample_result> expected;
                            beauty.reserve(16), aov.reserve(16);
                            for (int y = y0; y < y0 + rows; ++y)
                                for (int x = x0; x < x0 + 4; ++x) {
                                    beauty.push_back(pixel_sampler(7, x, y, 64, pass));
                                    aov.push_back(pixel_sampler(8, x, y, 64, pass));
                                    vec2 f = film_sample(beauty.back(), x, y);
                                    ray r{s.camera.position, camera_direction(s.camera, s.film, f.x, f.y)};
                                    samples.push_back({r, &beauty.back(), &aov.back()});
                                    sampler b = pixel_sampler(7, x, y, 64, pass),
                                            a = pixel_sampler(8, x, y, 64, pass);
                                    film_sample(b, x, y);
                                    expected.push_back(trace_sample(ctx, options, r, b, a));
                                }
                            std::vector<sample_result> got(samples.size());
                            trace_samples(ctx, options, samples, got);
                            SCOPED_TRACE(fmt::format("{} integrator, {} light sampling",
                                                     to_string(integrator), to_string(light)));
                            for (size_t i = 0; i < got.size(); ++i) {
                                const sample_result &g = got[i], &e = expected[i];
                                ASSERT_TRUE(same(g.radiance, e.radiance) && g.rays == e.rays &&
                                            same(g.first.albedo, e.first.albedo) &&
                                            same(g.first.normal, e.first.normal) &&
                                            g.first.depth == e.first.depth && g.first.ao == e.first.ao &&
                                            same(g.first.irradiance, e.first.irradiance) &&
                                            same(g.first.visible_irradiance, e.first.visible_irradiance))
                                    << "block " << x0 << ", " << y0 << " lane " << i;
                            }
                        }
                    }
}

// Embree's packets of 16, 8 and 4 and single rays (the native width varies by CPU; a wider one is
// emulated): the same hits, lane for lane, idle lanes and short packets included.
TEST(bvh, packets_of_every_width_hit_what_single_rays_hit) {
    scene s = default_scene_64x48();
    bvh single(s, 1);
    pcg32 rng(5, 9);
    auto uniform = [&] { return to_unit_float(rng.next()); };
    auto same = [](const std::optional<hit>& a, const std::optional<hit>& b) {
        return a.has_value() == b.has_value() &&
               (!a || (a->t == b->t && a->mesh == b->mesh && a->triangle == b->triangle && a->u == b->u &&
                       a->v == b->v));
    };
    int traced = 0, hit_count = 0;
    for (int width : {16, 8, 4, 1}) {
        bvh packets(s, width);
        EXPECT_EQ(packets.packet_width(), width);
        for (int trial = 0; trial < 200; ++trial) {
            size_t n = trial % 3 == 0 ? 16 : 1 + rng.next() % 16;
            std::vector<ray> rays(n);
            std::vector<std::optional<hit>> hits(n);
            bool active[16];
            for (size_t k = 0; k < n; ++k) {
                // from the camera into the film, or from a point in the scene's box every way
                vec2 f{uniform() * 64, uniform() * 48};
                vec3 d = trial % 2 ? camera_direction(s.camera, s.film, f.x, f.y)
                                   : normalize(vec3{uniform() - 0.5f, uniform() - 0.5f, uniform() - 0.5f});
                vec3 o =
                    trial % 2 ? s.camera.position : vec3{uniform() * 2 - 1, uniform(), uniform() * 2 - 1};
                rays[k] = {o, d, trial % 5 == 0 ? uniform() * 2 : INFINITY};
                active[k] = rng.next() % 4 != 0;
            }
            packets.intersect(rays, std::span(active, n), hits, trial % 2 == 1);
            for (size_t k = 0; k < n; ++k) {
                if (!active[k]) continue;
                ASSERT_TRUE(same(hits[k], single.intersect(rays[k])))
                    << "width " << width << ", trial " << trial << ", lane " << k;
                ++traced;
                if (hits[k]) ++hit_count;
            }
        }
    }
    EXPECT_GT(hit_count, traced / 4);  // the rays meet the scene, not only the sky
}

TEST(sampler, sobol_second_dimension_is_the_known_sequence) {
    const float expected[8] = {0, 0.5f, 0.75f, 0.25f, 0.625f, 0.125f, 0.375f, 0.875f};
    for (uint32_t i = 0; i < 8; ++i) EXPECT_EQ(sobol_2d(i).y, expected[i]) << i;
}

TEST(sampler, first_draws_of_a_pixel_are_a_0_2_net) {
    // For 2^m samples of one pixel, each elementary interval of area 2^-m holds one point.
    for (int draw = 0; draw < sampler::stratified_draws; ++draw)
        for (int m = 2; m <= 8; m += 2) {
            uint32_t n = 1u << m;
            for (int kx = 0; kx <= m; ++kx) {
                uint32_t cells_x = 1u << kx, cells_y = 1u << (m - kx);
                std::vector<int> count(n, 0);
                for (uint32_t i = 0; i < n; ++i) {
                    sampler s(11, 1234, i);
                    vec2 u;
                    for (int d = 0; d <= draw; ++d) u = s.next2d();
                    ++count[size_t(uint32_t(u.y * float(cells_y)) * cells_x +
                                   uint32_t(u.x * float(cells_x)))];
                }
                for (int c : count) ASSERT_EQ(c, 1) << "draw " << draw << ", m " << m << ", kx " << kx;
            }
        }
}

TEST(sampler, sobol_dimensions_2_and_3_are_joe_and_kuos) {
    // By hand from d = 3 (x^2 + x + 1; m = 1, 3) and d = 4 (x^3 + x + 1; m = 1, 3, 1): the
    // recurrence gives m_3 = 3 and m_4 = 9 for d = 3, and m_4 = 5 for d = 4.
    const vec2 expected[] = {{0, 0}, {0.5f, 0.5f}, {0.75f, 0.75f}, {0.25f, 0.25f}, {0.375f, 0.125f}};
    for (uint32_t i = 0; i < 5; ++i) {
        EXPECT_EQ(sobol_2d_dimensions_2_3(i).x, expected[i].x) << i;
        EXPECT_EQ(sobol_2d_dimensions_2_3(i).y, expected[i].y) << i;
    }
    EXPECT_EQ(sobol_2d_dimensions_2_3(8).x, 0.5625f);
    EXPECT_EQ(sobol_2d_dimensions_2_3(8).y, 0.3125f);
}

// Whether every elementary interval of volume 2^(t - m) over the points' coordinates holds 2^t
// of the 2^m points: a (t,m,s)-net.
bool is_net(const std::vector<std::vector<float>>& points, int m, int t) {
    size_t dims = points[0].size();
    int k = m - t;
    std::vector<int> digits(dims, 0);  // how many binary digits of each coordinate the cell fixes
    std::function<bool(size_t, int)> each_split = [&](size_t d, int left) {
        if (d + 1 == dims) {
            digits[d] = left;
            std::vector<int> count(size_t(1) << k, 0);
            for (const auto& p : points) {
                size_t cell = 0;
                for (size_t c = 0; c < dims; ++c)
                    cell = (cell << digits[c]) | size_t(p[c] * float(1 << digits[c]));
                ++count[cell];
            }
            for (int c : count)
                if (c != 1 << t) return false;
            return true;
        }
        for (int n = 0; n <= left; ++n) {
            digits[d] = n;
            if (!each_split(d + 1, left - n)) return false;
        }
        return true;
    };
    return each_split(0, k);
}

std::vector<std::vector<float>> film_and_draw(int m, vec2 (*draw)(const sampler&)) {
    std::vector<std::vector<float>> points;
    for (uint32_t i = 0; i < (1u << m); ++i) {
        sampler s(11, 1234, i);
        vec2 film = s.draw2d(sample_dimension::film), u = draw(s);
        points.push_back({film.x, film.y, u.x, u.y});
    }
    return points;
}

TEST(sampler, the_film_joint_draw_and_the_film_point_are_one_4d_net) {
    auto joint = [](const sampler& s) { return s.film_joint_draw2d(sample_dimension::bsdf(0)); };
    auto padded = [](const sampler& s) { return s.draw2d(sample_dimension::bsdf(0)); };
    for (int m = 3; m <= 10; ++m) {
        std::vector<std::vector<float>> points = film_and_draw(m, joint);
        EXPECT_TRUE(is_net(points, m, 3)) << "m " << m;
        std::vector<std::vector<float>> own;
        for (const auto& p : points) own.push_back({p[2], p[3]});
        EXPECT_TRUE(is_net(own, m, 2)) << "m " << m;
    }
    // The test can tell: t = 3 is tight at m = 8, and the padded draw, independent of the film
    // point, makes no 4D net.
    EXPECT_FALSE(is_net(film_and_draw(8, joint), 8, 2));
    EXPECT_FALSE(is_net(film_and_draw(8, padded), 8, 3));
}

// Whatever the number of draws made ahead (all of precomputed_draws, or fewer).
TEST(sampler, a_batch_gives_the_constructors_streams) {
    for (int ahead : {0, 1, sampler::precomputed_draws})
        for (uint32_t index : {0u, 1u, 5u, 1000u, 0xffffffffu})
            for (size_t n : {size_t(1), size_t(7), sampler::batch_size}) {
                std::vector<uint64_t> pixels;
                for (size_t k = 0; k < n; ++k) pixels.push_back(k * 7919 + index);
                std::vector<sampler> batch(n);
                sampler::make_batch(42, pixels, index, batch, ahead);
                for (size_t k = 0; k < n; ++k) {
                    sampler one(42, pixels[k], index);
                    for (int draw = 0; draw < sampler::stratified_draws + 2; ++draw) {
                        vec2 a = batch[k].next2d(), b = one.next2d();
                        ASSERT_TRUE(a.x == b.x && a.y == b.y)
                            << "ahead " << ahead << " index " << index << " pixel " << k << " draw " << draw;
                    }
                }
            }
}

TEST(sampler, streams_differ_between_pixels) {
    sampler a(1, 10, 0), b(1, 11, 0);
    EXPECT_NE(a.next2d().x, b.next2d().x);
}

}  // namespace
}  // namespace iblab
