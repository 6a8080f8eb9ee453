// Filtered environment lookups: the ray differentials against finite differences of the very
// rays they describe, the footprint in texels against the map's own mapping, the mip chain, and
// the filter against what it must give for a constant map, a point footprint and a footprint of
// exactly one coarser texel. Last, the mirror sphere alone under its map, the lookups' whole job.
#include <gtest/gtest.h>

#include <cmath>

#include "approx/approx_render.h"
#include "approx/env_filter.h"
#include "approx/ray_differentials.h"
#include "compare/flip.h"
#include "compare/metrics.h"
#include "renderer/bsdf.h"
#include "renderer/integrator.h"
#include "renderer/render.h"
#include "renderer/rng.h"
#include "study/study_reference.h"
#include "tests/test_scenes.h"

namespace iblab {
namespace {

vec3 random_direction(pcg32& rng) {
    float z = 1 - 2 * to_unit_float(rng.next()), phi = 2 * pi * to_unit_float(rng.next());
    float r = std::sqrt(std::max(0.0f, 1 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
}

float max_abs(vec3 a) {
    return std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)});
}

// A smooth unit sphere seen from the front, filling much of a 64 x 64 film.
struct sphere_view {
    scene s;
    bvh accel;
    float tan_half;
    explicit sphere_view(bool smooth = true)
        : s(testing::make_scene({testing::make_sphere({0, 0, 0}, 1, 96, 48, smooth, 0)}, {testing::mirror()},
                                constant_envmap(vec3(1)),
                                look_at({0.3f, 0.4f, 3}, {0, 0, 0}, {0, 1, 0}, 0.9f), 64, 64)),
          accel(s),
          tan_half(std::tan(s.camera.yfov / 2)) {}
    ray at(float x, float y) const {
        return {s.camera.position, camera_direction(s.camera, s.film, x, y, tan_half)};
    }
};

TEST(lookup_footprint, the_camera_differential_is_the_change_of_the_next_pixels_ray) {
    sphere_view v;
    const float h = 1e-2f;
    for (float x : {3.5f, 20.25f, 60.0f})
        for (float y : {1.5f, 33.0f, 50.75f}) {
            vec3 d = v.at(x, y).direction;
            direction_differential dd = camera_ray_differential(v.s.camera, v.s.film, d, v.tan_half, 0.5f);
            vec3 fx = (v.at(x + h, y).direction - v.at(x - h, y).direction) / (2 * h) * 0.5f;
            vec3 fy = (v.at(x, y + h).direction - v.at(x, y - h).direction) / (2 * h) * 0.5f;
            EXPECT_LT(max_abs(dd.dx - fx), 2e-3f * length(fx)) << x << " " << y;
            EXPECT_LT(max_abs(dd.dy - fy), 2e-3f * length(fy)) << x << " " << y;
        }
}

// The reflected (and refracted) direction at film point (x, y), from the traced hit's normal.
std::optional<vec3> reflected_at(const sphere_view& v, float x, float y) {
    ray r = v.at(x, y);
    std::optional<hit> h = v.accel.intersect(r);
    if (!h) return std::nullopt;
    vec3 n = make_surface(v.s, *h, -r.direction).ns;
    return r.direction - n * (2 * dot(n, r.direction));
}

TEST(lookup_footprint, the_reflected_vectors_differential_is_its_change_across_the_film) {
    // on a smooth sphere the normal turns across the pixel: the differential must follow it
    sphere_view v;
    const float h = 0.05f;
    int checked = 0;
    for (float x = 14.3f; x < 50; x += 7)
        for (float y = 14.6f; y < 50; y += 7) {
            ray r = v.at(x, y);
            std::optional<hit> hh = v.accel.intersect(r);
            auto px = reflected_at(v, x + h, y), mx = reflected_at(v, x - h, y);
            auto py = reflected_at(v, x, y + h), my = reflected_at(v, x, y - h);
            if (!hh || !px || !mx || !py || !my) continue;
            direction_differential di =
                camera_ray_differential(v.s.camera, v.s.film, r.direction, v.tan_half, 1);
            surface_differential sd = hit_differential(v.s, *hh, r, {{}, {}, di});
            vec3 n = make_surface(v.s, *hh, -r.direction).ns;
            direction_differential dr = reflect_differential(r.direction, n, di, {sd.dndx, sd.dndy});
            vec3 fx = (*px - *mx) / (2 * h), fy = (*py - *my) / (2 * h);
            // finite differences over neighbouring triangles: a few per cent
            EXPECT_LT(length(dr.dx - fx), 0.05f * length(fx) + 1e-4f) << x << " " << y;
            EXPECT_LT(length(dr.dy - fy), 0.05f * length(fy) + 1e-4f) << x << " " << y;
            // the hit point moves as the next rays' hits do
            auto point = [&](float px_, float py_) {
                ray q = v.at(px_, py_);
                return q.origin + q.direction * v.accel.intersect(q)->t;
            };
            vec3 dpx = (point(x + h, y) - point(x - h, y)) / (2 * h);
            EXPECT_LT(length(sd.dpdx - dpx), 0.02f * length(dpx)) << x << " " << y;
            ++checked;
        }
    EXPECT_GT(checked, 20);
}

TEST(lookup_footprint, the_refracted_vectors_differential_is_glsl_refracts_change) {
    pcg32 r(7, 1);
    for (int i = 0; i < 200; ++i) {
        vec3 n = random_direction(r), di_dx = random_direction(r) * 0.3f, dn_dx = random_direction(r) * 0.2f;
        vec3 in = random_direction(r);
        if (dot(in, n) > 0) in = -in;
        for (float eta : {1 / 1.5f, 1.5f}) {
            vec3 t = glsl_refract(in, n, eta);
            if (is_black(t)) continue;
            const float h = 1e-3f;
            vec3 tp = glsl_refract(normalize(in + di_dx * h), normalize(n + dn_dx * h), eta);
            vec3 tm = glsl_refract(normalize(in - di_dx * h), normalize(n - dn_dx * h), eta);
            if (is_black(tp) || is_black(tm)) continue;
            // the differentials of unit vectors are tangent to them
            vec3 di = di_dx - in * dot(in, di_dx), dn = dn_dx - n * dot(n, dn_dx);
            direction_differential d = refract_differential(in, n, eta, {di, di}, {dn, dn});
            vec3 f = (tp - tm) / (2 * h);
            EXPECT_LT(length(d.dx - f), 0.02f * length(f) + 2e-3f) << i << " eta " << eta;
        }
    }
}

// A lat-long or cube map of a smooth, non-constant function of the direction.
envmap smooth_map(env_layout layout, int width, int height) {
    envmap env;
    env.layout = layout;
    env.width = width;
    env.height = height;
    env.rotation_deg = 30;
    env.texels.resize(size_t(width) * size_t(height) * (layout == env_layout::cube ? 6 : 1));
    for (int t = 0; t < env.texel_count(); ++t)
        if (auto d = texel_point_direction(env, t, {0.5f, 0.5f}))
            env.texels[size_t(t)] = vec3(1 + d->x, 2 + d->y * d->z, 1.5f + 0.5f * d->z);
    return env;
}

// Where a map-frame direction lands on the map's image, in texels, by CONVENTIONS.md section 2's
// mappings (the face of a cube map beside it).
std::pair<int, vec2> texel_position(const envmap& env, vec3 d) {
    float w = float(env.width), h = float(env.height);
    switch (env.layout) {
        case env_layout::latlong:
            return {0, {(0.5f + std::atan2(d.z, d.x) / (2 * pi)) * w, std::acos(d.y) / pi * h}};
        case env_layout::cube: {
            cube_coords c = cube_face(d);
            return {c.face, {(c.sc + 1) / 2 * w, (c.tc + 1) / 2 * h}};
        }
        case env_layout::angular: {
            float rho = std::acos(d.z) / pi, r = std::hypot(d.x, d.y);
            return {0, {(d.x / r * rho + 1) / 2 * w, (1 - d.y / r * rho) / 2 * h}};
        }
    }
    return {};
}

TEST(lookup_footprint, the_footprint_in_texels_is_the_change_of_the_texel_position) {
    // a direction moved a little along a tangent lands where the footprint says (away from the
    // lat-long seam, the cube's edges and the angular map's rim, where the position jumps)
    pcg32 r(3, 2);
    for (env_layout layout : {env_layout::latlong, env_layout::cube, env_layout::angular}) {
        envmap env = smooth_map(layout, layout == env_layout::latlong ? 64 : 32, 32);
        int checked = 0;
        for (int i = 0; i < 400; ++i) {
            vec3 d = random_direction(r), t = random_direction(r);
            t = normalize(t - d * dot(d, t)) * 0.3f;
            const float h = 1e-3f;
            auto [fa, pa] = texel_position(env, map_from_world(env, normalize(d + t * h)));
            auto [fb, pb] = texel_position(env, map_from_world(env, normalize(d - t * h)));
            vec2 numeric{(pa.x - pb.x) / (2 * h), (pa.y - pb.y) / (2 * h)};
            if (fa != fb || std::abs(pa.x - pb.x) > 1 || map_from_world(env, d).z < -0.9f) continue;
            vec2 f = texel_footprint(env, d, t);
            float tolerance = 0.01f * std::hypot(numeric.x, numeric.y) + 0.01f;
            EXPECT_NEAR(f.x, numeric.x, tolerance) << to_string(layout) << " " << i;
            EXPECT_NEAR(f.y, numeric.y, tolerance) << to_string(layout) << " " << i;
            ++checked;
        }
        EXPECT_GT(checked, 300) << to_string(layout);
    }
}

TEST(lookup_footprint, each_mip_level_keeps_the_mean_and_halves_down_to_one_texel) {
    for (env_layout layout : {env_layout::latlong, env_layout::cube}) {
        envmap env = smooth_map(layout, layout == env_layout::latlong ? 48 : 24, 24);
        std::vector<envmap> levels = coarser_mip_levels(env);
        auto mean = [](const envmap& m) {
            vec3 sum;
            for (vec3 t : m.texels) sum += t;
            return sum / float(m.texels.size());
        };
        // 48x24 -> 24x12 -> 12x6 -> 6x3 -> 3x1 -> 1x1 (an odd side: its last texel alone)
        ASSERT_FALSE(levels.empty());
        EXPECT_EQ(levels.back().width, 1);
        EXPECT_EQ(levels.back().height, 1);
        EXPECT_EQ(levels[0].width, env.width / 2);
        EXPECT_EQ(levels[0].texels.size(), env.texels.size() / 4);
        EXPECT_EQ(levels[0].rotation_deg, env.rotation_deg);
        for (size_t l = 0; l < 3; ++l)  // the sides even: the exact mean
            EXPECT_LT(max_abs(mean(levels[l]) - mean(env)), 1e-4f) << to_string(layout) << " " << l;
        // a side of 1 averages the two texels beside each other (3 x 1 to 1 x 1: the first two)
        if (layout == env_layout::latlong) {
            const envmap &last = levels.back(), &above = levels[levels.size() - 2];
            ASSERT_EQ(above.width, 3);
            ASSERT_EQ(above.height, 1);
            EXPECT_LT(max_abs(last.texels[0] - (above.texels[0] + above.texels[1]) / 2), 1e-6f);
        }
        // a texel of level 1 is its 2 x 2 above
        const envmap& l0 = levels[0];
        vec3 box = (env.texels[0] + env.texels[1] + env.texels[size_t(env.width)] +
                    env.texels[size_t(env.width) + 1]) /
                   4;
        EXPECT_LT(max_abs(l0.texels[0] - box), 1e-6f);
    }
}

// Two tangents at d whose footprints are `x` and `y` texels long, along the map's rows and columns.
direction_differential footprint_of(const envmap& env, vec3 d, float x, float y) {
    vec3 md = map_from_world(env, d);
    vec3 east = normalize(vec3(-md.z, 0, md.x)), south = normalize(cross(east, md));
    vec3 dx = world_from_map(env, east), dy = world_from_map(env, south);
    vec2 fx = texel_footprint(env, d, dx), fy = texel_footprint(env, d, dy);
    return {dx * (x / std::hypot(fx.x, fx.y)), dy * (y / std::hypot(fy.x, fy.y))};
}

TEST(lookup_footprint,
     the_filter_is_bilinear_for_a_point_the_coarser_level_for_its_texel_and_exact_for_a_constant) {
    envmap env = smooth_map(env_layout::latlong, 256, 128);
    std::vector<envmap> levels = coarser_mip_levels(env);  // levels[l - 1] is level l
    pcg32 r(5, 3);
    int checked = 0;
    for (int i = 0; i < 100; ++i) {
        vec3 d = random_direction(r);
        if (std::abs(map_from_world(env, d).y) > 0.8f) continue;  // away from the poles' stretch
        for (lookup_filter filter : {lookup_filter::trilinear, lookup_filter::anisotropic}) {
            lookup_settings lookup{filter, 16};
            // a footprint far below a texel: the full-size map's bilinear lookup
            EXPECT_EQ(sample_filtered(env, levels, d, footprint_of(env, d, 1e-3f, 1e-3f), lookup).x,
                      sample_bilinear(env, d).x);
            // four texels square: level 2, the one whose texels are four across
            vec3 square = sample_filtered(env, levels, d, footprint_of(env, d, 4, 4), lookup);
            EXPECT_LT(max_abs(square - sample_bilinear(levels[1], d)), 1e-5f) << to_string(filter);
        }
        // eight texels by 4.2: trilinear takes level 3; anisotropic two probes of level 2, a
        // quarter of the long axis either side of the centre
        direction_differential long_one = footprint_of(env, d, 8, 8 / 1.9f);
        vec3 tri = sample_filtered(env, levels, d, long_one, {lookup_filter::trilinear, 16});
        EXPECT_LT(max_abs(tri - sample_bilinear(levels[2], d)), 1e-5f);
        vec3 aniso = sample_filtered(env, levels, d, long_one, {lookup_filter::anisotropic, 16});
        vec3 probes = (sample_bilinear(levels[1], normalize(d + long_one.dx * 0.25f)) +
                       sample_bilinear(levels[1], normalize(d - long_one.dx * 0.25f))) /
                      2;
        EXPECT_LT(max_abs(aniso - probes), 1e-5f);
        // at most max_anisotropy probes: 64 by 1 takes 4, of level log2(64 / 4) = 4
        vec3 capped =
            sample_filtered(env, levels, d, footprint_of(env, d, 64, 1), {lookup_filter::anisotropic, 4});
        vec3 four;
        for (float f : {-0.375f, -0.125f, 0.125f, 0.375f})
            four += sample_bilinear(levels[3], normalize(d + footprint_of(env, d, 64, 1).dx * f)) / 4;
        EXPECT_LT(max_abs(capped - four), 1e-5f);
        // a bias of -1 reads eight texels square as level 2
        vec3 biased =
            sample_filtered(env, levels, d, footprint_of(env, d, 8, 8), {lookup_filter::trilinear, 16, -1});
        EXPECT_LT(max_abs(biased - sample_bilinear(levels[1], d)), 1e-5f);
        ++checked;
    }
    EXPECT_GT(checked, 50);
    // a constant map is constant whatever the footprint
    envmap flat = constant_envmap(vec3(0.25f, 2, 3), 64, 32);
    std::vector<envmap> flat_levels = coarser_mip_levels(flat);
    for (int i = 0; i < 50; ++i) {
        vec3 d = random_direction(r);
        direction_differential big{random_direction(r) * 0.7f, random_direction(r) * 0.05f};
        vec3 c = sample_filtered(flat, flat_levels, d, big, {lookup_filter::anisotropic, 16});
        EXPECT_LT(max_abs(c - vec3(0.25f, 2, 3)), 1e-5f);
    }
}

TEST(lookup_footprint, filtered_lookups_take_the_mirror_sphere_within_the_default_budget) {
    // scenes/mirror_sphere.json: a mirror alone under the courtyard map, nothing else to reflect.
    // Bilinear at the ground truth's four rays aliases the map's detail (HDR-FLIP 0.058 at this
    // size); filtered over each sample's quarter of the pixel it is within the study's default
    // budget, HDR-FLIP 0.05.
    scene s = load_scene({std::string(IBLAB_SOURCE_DIR) + "/scenes/mirror_sphere.json", "", {}, {}});
    bvh accel(s);
    render_options gt;
    gt.integrator = integrator_type::direct;
    gt.spp = 512;
    gt.quiet = true;
    gt.aovs = {aov_kind::material_id};
    render_result truth = render(s, accel, gt);
    const pixel_mask objects = object_mask(truth.layers[0].second);
    auto flip_of = [&](lookup_settings lookup) {
        approx_options o;
        o.spp = 4;
        o.lookup = lookup;
        image img = render_approx(s, accel, o).beauty;
        return mean_over(hdr_flip(truth.beauty, img).error, objects);
    };
    double bilinear = flip_of({}), anisotropic = flip_of({lookup_filter::anisotropic, 16, 0}),
           matched = flip_of({lookup_filter::anisotropic, 16, matched_lod_bias});
    EXPECT_GT(bilinear, 0.05);
    EXPECT_LT(anisotropic, 0.04);
    EXPECT_LT(matched, anisotropic);
}

}  // namespace
}  // namespace iblab
