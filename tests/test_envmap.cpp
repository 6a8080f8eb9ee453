// Environment maps against CONVENTIONS.md section 2: the three mappings (written out again here
// as independent oracles), exact texel solid angles, seams and poles, rotation, loading, and the
// background a camera sees through the whole renderer.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "core/error.h"
#include "core/image.h"
#include "renderer/bvh.h"
#include "renderer/render.h"
#include "renderer/rng.h"
#include "scene/camera.h"
#include "scene/envmap.h"
#include "tests/temp_files.h"
#include "tests/test_scenes.h"

namespace iblab {
namespace {

namespace fs = std::filesystem;
constexpr double pi_d = std::numbers::pi;

// --- oracles: the section 2 formulas, from image coordinates to a direction ---

vec3 to_vec3(double x, double y, double z) {
    return {float(x), float(y), float(z)};
}

// u, v in [0, 1], v = 0 the top row.
vec3 latlong_direction(double u, double v) {
    double phi = 2 * pi_d * (u - 0.5), theta = pi_d * v;
    return to_vec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
}

// The OpenGL table solved for the direction: s, t in [0, 1] on face 0..5 (+X -X +Y -Y +Z -Z).
vec3 cube_direction(int face, double s, double t) {
    double sc = 2 * s - 1, tc = 2 * t - 1;
    switch (face) {
        case 0: return normalize(to_vec3(1, -tc, -sc));    // sc = -z, tc = -y
        case 1: return normalize(to_vec3(-1, -tc, sc));    // sc = +z, tc = -y
        case 2: return normalize(to_vec3(sc, 1, tc));      // sc = +x, tc = +z
        case 3: return normalize(to_vec3(sc, -1, -tc));    // sc = +x, tc = -z
        case 4: return normalize(to_vec3(sc, -tc, 1));     // sc = +x, tc = -y
        default: return normalize(to_vec3(-sc, -tc, -1));  // sc = -x, tc = -y
    }
}

// (a, b) in the unit disk, a to the right, b up: inverse of (a, b) = (x r, y r).
vec3 angular_direction(double a, double b) {
    double rho = std::hypot(a, b);
    if (rho == 0) return {0, 0, 1};
    double theta = pi_d * rho;
    return to_vec3(a / rho * std::sin(theta), b / rho * std::sin(theta), std::cos(theta));
}

// A map whose texel i holds (i, 0, 0), so that a lookup names its texel.
envmap indexed_map(env_layout layout, int width, int height) {
    envmap env;
    env.layout = layout;
    env.width = width;
    env.height = height;
    int count = width * height * (layout == env_layout::cube ? 6 : 1);
    for (int i = 0; i < count; ++i) env.texels.push_back({float(i), 0, 0});
    return env;
}

bool same(vec3 a, vec3 b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
}
std::string str(vec3 a) {
    return fmt::format("({}, {}, {})", a.x, a.y, a.z);
}

double angle_between(vec3 a, vec3 b) {
    return std::atan2(double(length(cross(a, b))), double(dot(a, b)));
}

// --- mappings ---

TEST(envmap, latlong_mapping) {
    const int w = 64, h = 32;
    envmap env = indexed_map(env_layout::latlong, w, h);
    auto column = [&](vec3 d) { return texel_index(env, normalize(d)) % w; };
    auto row = [&](vec3 d) { return texel_index(env, normalize(d)) / w; };
    const float e = 1e-3f;
    // +X is the centre u = 0.5, the line between columns w/2 - 1 and w/2; phi grows towards +Z.
    EXPECT_EQ(column({1, 0.1f, e}), w / 2);
    EXPECT_EQ(column({1, 0.1f, -e}), w / 2 - 1);
    // +Z is u = 0.75, -Z is u = 0.25.
    EXPECT_EQ(column({-e, -0.2f, 1}), 3 * w / 4);
    EXPECT_EQ(column({e, -0.2f, 1}), 3 * w / 4 - 1);
    EXPECT_EQ(column({e, 0.3f, -1}), w / 4);
    EXPECT_EQ(column({-e, 0.3f, -1}), w / 4 - 1);
    // -X is the u = 0/1 seam.
    EXPECT_EQ(column({-1, 0, e}), w - 1);
    EXPECT_EQ(column({-1, 0, -e}), 0);
    // +Y is the top row, -Y the bottom row, the equator between rows h/2 - 1 and h/2.
    EXPECT_EQ(row({0, 1, 0}), 0);
    EXPECT_EQ(row({0, -1, 0}), h - 1);
    EXPECT_EQ(row({1, e, 0}), h / 2 - 1);
    EXPECT_EQ(row({1, -e, 0}), h / 2);
    // v = acos(y) / pi, not linear in y: y = cos(0.3 pi) is v = 0.3, row 9.6.
    EXPECT_EQ(row(to_vec3(std::sin(0.3 * pi_d), std::cos(0.3 * pi_d), 0)), 9);

    // Every texel centre of the oracle falls in its own texel, and the lookup returns it.
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            vec3 d = latlong_direction((i + 0.5) / w, (j + 0.5) / h);
            ASSERT_EQ(texel_index(env, d), j * w + i) << "texel (" << i << ", " << j << ")";
            ASSERT_EQ(env_radiance(env, d).x, float(j * w + i));
        }
}

TEST(envmap, cube_mapping) {
    const int n = 10;  // s * n and t * n below fall inside texels, not on their edges
    envmap env = indexed_map(env_layout::cube, n, n);
    struct table_row {
        const char* face_name;
        int face;
        vec3 d;
        double s, t;  // worked out by hand from the table: s = (sc / ma + 1) / 2, ...
    };
    const table_row rows[] = {
        {"+X", 0, {1, -0.5f, 0.25f}, 0.375, 0.75},   // sc = -z, tc = -y
        {"-X", 1, {-1, -0.5f, 0.25f}, 0.625, 0.75},  // sc = +z, tc = -y
        {"+Y", 2, {-0.5f, 1, 0.25f}, 0.25, 0.625},   // sc = +x, tc = +z
        {"-Y", 3, {-0.5f, -1, 0.25f}, 0.25, 0.375},  // sc = +x, tc = -z
        {"+Z", 4, {-0.5f, 0.25f, 1}, 0.25, 0.375},   // sc = +x, tc = -y
        {"-Z", 5, {-0.5f, 0.25f, -1}, 0.75, 0.375},  // sc = -x, tc = -y
    };
    for (const table_row& r : rows) {
        int texel = texel_index(env, normalize(r.d));
        int expected = r.face * n * n + int(r.t * n) * n + int(r.s * n);
        EXPECT_EQ(texel, expected) << r.face_name << ": face " << texel / (n * n) << " row " << texel / n % n
                                   << " column " << texel % n;
        // The scale of the direction does not matter (ma divides it out).
        EXPECT_EQ(texel_index(env, r.d * 3.0f), expected) << r.face_name;
    }
    // Ties: x before y before z.
    auto face = [&](vec3 d) { return texel_index(env, normalize(d)) / (n * n); };
    EXPECT_EQ(face({1, 1, 0}), 0);
    EXPECT_EQ(face({-1, 1, 0}), 1);
    EXPECT_EQ(face({1, 0, 1}), 0);
    EXPECT_EQ(face({1, 1, 1}), 0);
    EXPECT_EQ(face({0, 1, 1}), 2);
    EXPECT_EQ(face({0, -1, -1}), 3);

    // Every texel centre of the oracle falls in its own texel.
    for (int f = 0; f < 6; ++f)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                ASSERT_EQ(texel_index(env, cube_direction(f, (i + 0.5) / n, (j + 0.5) / n)),
                          (f * n + j) * n + i)
                    << "face " << f << " texel (" << i << ", " << j << ")";
}

TEST(envmap, angular_mapping) {
    const int n = 11;  // odd: the centre is a texel centre
    envmap env = indexed_map(env_layout::angular, n, n);
    auto cell = [&](vec3 d) {
        int t = texel_index(env, normalize(d));
        return std::pair{t % n, t / n};
    };
    const int mid = n / 2;
    EXPECT_EQ(cell({0, 0, 1}), std::pair(mid, mid));  // the centre is +Z
    // +X at (a, b) = (0.5, 0): right of centre; +Y at (0, 0.5): above it; -X left, -Y below.
    EXPECT_EQ(cell({1, 0, 0}), std::pair(int(0.75 * n), mid));
    EXPECT_EQ(cell({-1, 0, 0}), std::pair(int(0.25 * n), mid));
    EXPECT_EQ(cell({0, 1, 0}), std::pair(mid, int(0.25 * n)));
    EXPECT_EQ(cell({0, -1, 0}), std::pair(mid, int(0.75 * n)));
    // r = acos(z) / (pi sqrt(x^2 + y^2)): 60 degrees from +Z towards +X is a = 1/3.
    EXPECT_EQ(cell({float(std::sin(pi_d / 3)), 0, 0.5f}), std::pair(int((1 + 1 / 3.0) / 2 * n), mid));

    // The rim is -Z: directions a hair from -Z land in texels at the rim, on their side.
    for (double psi = 0; psi < 2 * pi_d; psi += 0.1) {
        double delta = 1e-3;
        vec3 d = to_vec3(std::sin(delta) * std::cos(psi), std::sin(delta) * std::sin(psi), -std::cos(delta));
        auto [i, j] = cell(d);
        double a = 2 * (i + 0.5) / n - 1, b = 1 - 2 * (j + 0.5) / n;
        EXPECT_GT(std::hypot(a, b), 1 - 1.5 * 2.0 / n) << "psi " << psi;
        EXPECT_GT(a * std::cos(psi) + b * std::sin(psi), 0.5) << "psi " << psi;
    }

    // Every texel centre inside the disk falls in its own texel.
    const int m = 16;
    envmap big = indexed_map(env_layout::angular, m, m);
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) {
            double a = 2 * (i + 0.5) / m - 1, b = 1 - 2 * (j + 0.5) / m;
            if (std::hypot(a, b) > 0.999) continue;
            ASSERT_EQ(texel_index(big, angular_direction(a, b)), j * m + i)
                << "texel (" << i << ", " << j << ")";
        }
}

// texel_point_direction is what the sampler draws with: all of a texel's square maps back into it.
TEST(envmap, texel_point_direction_round_trip) {
    pcg32 rng(7, 1);
    for (envmap env : {indexed_map(env_layout::latlong, 24, 12), indexed_map(env_layout::cube, 5, 5),
                       indexed_map(env_layout::angular, 20, 20)}) {
        SCOPED_TRACE(to_string(env.layout));
        for (int texel = 0; texel < env.texel_count(); ++texel) {
            std::optional<vec3> centre = texel_point_direction(env, texel, {0.5f, 0.5f});
            if (env.layout == env_layout::angular) {
                double a = 2 * (texel % env.width + 0.5) / env.width - 1;
                double b = 1 - 2 * (texel / env.width + 0.5) / env.height;
                EXPECT_EQ(centre.has_value(), std::hypot(a, b) <= 1) << "texel " << texel;
                if (!centre) continue;
            }
            ASSERT_TRUE(centre.has_value()) << "texel " << texel;
            EXPECT_NEAR(length(*centre), 1, 1e-6);
            EXPECT_EQ(texel_index(env, *centre), texel);
            // Anywhere in the square, its very edges and corners too: the sampler relies on the
            // lookup of a sampled direction giving back the sampled texel.
            const float last = 0x1.fffffep-1f;  // the largest uniform float below 1
            std::vector<vec2> points = {{0, 0},    {last, 0},    {0, last}, {last, last},
                                        {0.5f, 0}, {0.5f, last}, {0, 0.5f}, {last, 0.5f}};
            for (int k = 0; k < 8; ++k)
                points.push_back({to_unit_float(rng.next()), to_unit_float(rng.next())});
            for (vec2 u : points)
                if (auto d = texel_point_direction(env, texel, u)) {
                    ASSERT_EQ(texel_index(env, *d), texel)
                        << "texel " << texel << " at " << u.x << ", " << u.y;
                }
        }
    }
}

double total_solid_angle(const envmap& env) {
    double sum = 0;
    for (int i = 0; i < env.texel_count(); ++i) sum += texel_solid_angle(env, i);
    return sum;
}

TEST(envmap, texel_solid_angles_sum_to_4pi) {
    for (auto [w, h] : {std::pair{64, 32}, {7, 3}, {1024, 512}})
        EXPECT_NEAR(total_solid_angle(indexed_map(env_layout::latlong, w, h)) / (4 * pi_d), 1, 1e-6) << w;
    for (int n : {1, 5, 64})
        EXPECT_NEAR(total_solid_angle(indexed_map(env_layout::cube, n, n)) / (4 * pi_d), 1, 1e-6) << n;
    for (int n : {16, 64, 257})
        EXPECT_NEAR(total_solid_angle(indexed_map(env_layout::angular, n, n)) / (4 * pi_d), 1, 1e-3) << n;

    // A lat-long row's exact solid angle, (2 pi / W)(cos theta0 - cos theta1). The renderer's pi
    // is a float (3e-8 relative): that moves the polar rows' cos theta1 by 1e-6 of their solid
    // angle.
    envmap env = indexed_map(env_layout::latlong, 64, 32);
    for (int row = 0; row < 32; ++row) {
        double exact = 2 * pi_d / 64 * (std::cos(pi_d * row / 32) - std::cos(pi_d * (row + 1) / 32));
        EXPECT_NEAR(texel_solid_angle(env, row * 64 + 5) / exact, 1, 1e-5) << "row " << row;
    }
}

// Whether an angular map's texel has a corner outside the unit disk.
bool cut_by_rim(const envmap& env, int texel) {
    if (env.layout != env_layout::angular) return false;
    int i = texel % env.width, j = texel / env.width;
    for (int ci : {i, i + 1})
        for (int cj : {j, j + 1})
            if (std::hypot(2.0 * ci / env.width - 1, 1 - 2.0 * cj / env.height) > 1) return true;
    return false;
}

// The sampler's pdf is probability / texel_jacobian: the jacobian must integrate over the texel's
// unit square to the texel's solid angle.
TEST(envmap, texel_jacobian_integrates_to_solid_angle) {
    for (envmap env : {indexed_map(env_layout::latlong, 16, 8), indexed_map(env_layout::cube, 6, 6),
                       indexed_map(env_layout::angular, 12, 12)}) {
        SCOPED_TRACE(to_string(env.layout));
        const int k = 64;
        for (int texel = 0; texel < env.texel_count(); ++texel) {
            double sum = 0;
            for (int j = 0; j < k; ++j)
                for (int i = 0; i < k; ++i)
                    if (auto d = texel_point_direction(env, texel, {(i + 0.5f) / k, (j + 0.5f) / k}))
                        sum += double(texel_jacobian(env, texel, *d));
            double expected = texel_solid_angle(env, texel);
            // Both are midpoint rules of a smooth density, except where the disk's rim cuts an
            // angular map's texel.
            double tolerance = cut_by_rim(env, texel) ? 2e-2 * expected + 1e-5 : 1e-4 * expected;
            EXPECT_NEAR(sum / (k * k), expected, tolerance) << "texel " << texel;
        }
    }
}

// Directions around the u = 0/1 seam and the poles always give a valid texel on the right side.
TEST(envmap, latlong_seam_and_pole_continuity) {
    const int w = 64, h = 32;
    envmap env = indexed_map(env_layout::latlong, w, h);
    pcg32 rng(3, 5);
    auto uniform = [&] { return double(to_unit_float(rng.next())); };
    for (int k = 0; k < 100000; ++k) {
        double y = 1.98 * uniform() - 0.99;
        double e = std::pow(10.0, -3 - 4 * uniform());  // 1e-3 .. 1e-7, well inside a texel
        double x = -std::sqrt(1 - y * y - e * e);
        int above = texel_index(env, to_vec3(x, y, e)), below = texel_index(env, to_vec3(x, y, -e));
        ASSERT_EQ(above % w, w - 1) << "z = +" << e << ", y = " << y;
        ASSERT_EQ(below % w, 0) << "z = -" << e << ", y = " << y;
        ASSERT_EQ(above / w, below / w);
    }
    // Exactly on the seam, either side is right, but never outside the map.
    for (float z : {0.0f, -0.0f}) {
        int t = texel_index(env, {-1, 0, z});
        EXPECT_TRUE(t % w == 0 || t % w == w - 1) << t;
        EXPECT_EQ(t / w, h / 2);
    }
    // Poles: exactly, with signed zeros, and with tiny perturbations (normalized or not).
    for (float pole : {1.0f, -1.0f}) {
        int expected_row = pole > 0 ? 0 : h - 1;
        for (vec3 d : {vec3{0, pole, 0}, vec3{-0.0f, pole, -0.0f}, vec3{0, pole * 1.0000001f, 0}}) {
            int t = texel_index(env, d);
            ASSERT_TRUE(t >= 0 && t < env.texel_count());
            EXPECT_EQ(t / w, expected_row);
        }
        for (int k = 0; k < 100000; ++k) {
            float e = float(std::pow(10.0, -2 - 6 * uniform()));
            float ex = e * float(2 * uniform() - 1), ez = e * float(2 * uniform() - 1);
            vec3 d{ex, pole, ez};
            if (k % 2) d = normalize(d);
            int t = texel_index(env, d);
            ASSERT_TRUE(t >= 0 && t < env.texel_count()) << t;
            ASSERT_EQ(t / w, expected_row) << ex << ", " << ez;
        }
    }
}

// Every layout gives an in-range texel for any direction, axes and signed zeros included.
TEST(envmap, lookup_never_out_of_range) {
    pcg32 rng(11, 2);
    auto component = [&] {
        // mostly ordinary values, often exact 0, -0, +-1 or tiny ones
        switch (rng.next() % 6) {
            case 0: return 0.0f;
            case 1: return -0.0f;
            case 2: return rng.next() % 2 ? 1.0f : -1.0f;
            case 3: return (rng.next() % 2 ? 1e-7f : -1e-7f) * to_unit_float(rng.next());
            default: return 2 * to_unit_float(rng.next()) - 1;
        }
    };
    for (envmap env : {indexed_map(env_layout::latlong, 16, 8), indexed_map(env_layout::cube, 4, 4),
                       indexed_map(env_layout::angular, 9, 9)}) {
        SCOPED_TRACE(to_string(env.layout));
        for (int k = 0; k < 100000; ++k) {
            vec3 d{component(), component(), component()};
            if (dot(d, d) == 0) continue;
            d = normalize(d);
            int t = texel_index(env, d);
            ASSERT_TRUE(t >= 0 && t < env.texel_count()) << d.x << ", " << d.y << ", " << d.z;
        }
    }
}

TEST(envmap, rotation) {
    envmap env = indexed_map(env_layout::latlong, 16, 8);
    env.rotation_deg = 90;
    // Counter-clockwise seen from above, right-handed about +Y: map +X turns to world -Z.
    vec3 w = world_from_map(env, {1, 0, 0});
    EXPECT_NEAR(w.x, 0, 1e-6);
    EXPECT_NEAR(w.y, 0, 1e-6);
    EXPECT_NEAR(w.z, -1, 1e-6);
    vec3 wz = world_from_map(env, {0, 0, 1});  // and map +Z to world +X
    EXPECT_NEAR(wz.x, 1, 1e-6);
    EXPECT_NEAR(wz.z, 0, 1e-6);
    vec3 m = map_from_world(env, {0, 0, -1});
    EXPECT_NEAR(m.x, 1, 1e-6);
    EXPECT_NEAR(m.z, 0, 1e-6);
    // What the world sees towards -Z is the map's +X, the image centre.
    EXPECT_EQ(env_radiance(env, normalize({0, 0.1f, -1})).x,
              float(texel_index(env, normalize({1, 0.1f, 0}))));

    // 30 degrees, and map_from_world inverts world_from_map.
    env.rotation_deg = 30;
    vec3 w30 = world_from_map(env, {1, 0, 0});
    EXPECT_NEAR(w30.x, std::cos(pi_d / 6), 1e-6);
    EXPECT_NEAR(w30.z, -std::sin(pi_d / 6), 1e-6);
    pcg32 rng(1, 1);
    for (int k = 0; k < 1000; ++k) {
        vec3 d = normalize({2 * to_unit_float(rng.next()) - 1, 2 * to_unit_float(rng.next()) - 1,
                            2 * to_unit_float(rng.next()) - 1});
        vec3 back = world_from_map(env, map_from_world(env, d));
        EXPECT_LT(length(back - d), 1e-6f);
        EXPECT_NEAR(map_from_world(env, d).y, d.y, 1e-7);
    }
}

// --- loading ---

// A fresh directory under the system's temporary one, removed with everything in it.
using testing::temp_dir;

// Writes an RGB EXR whose pixel (x, y) is pixel(x, y).
template <class F>
void write_rgb(const std::string& path, int w, int h, F pixel) {
    image img(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            vec3 v = pixel(x, y);
            for (int c = 0; c < 3; ++c) img.at(x, y, c) = v[c];
        }
    write_exr(path, {{"", &img}});
}

vec3 coordinates(int x, int y) {
    return {float(x), float(y), float(x + 100 * y)};
}

TEST(envmap, load_layout_from_aspect) {
    temp_dir dir;
    std::string latlong = dir.file("wide.exr"), angular = dir.file("probe.exr");
    write_rgb(latlong, 16, 8, coordinates);
    write_rgb(angular, 9, 9, coordinates);

    envmap a = load_envmap(latlong);
    EXPECT_EQ(a.layout, env_layout::latlong);
    EXPECT_EQ(a.width, 16);
    EXPECT_EQ(a.height, 8);
    EXPECT_EQ(a.file, latlong);
    ASSERT_EQ(a.texel_count(), 16 * 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) EXPECT_EQ(a.texels[size_t(y * 16 + x)].z, coordinates(x, y).z);

    envmap b = load_envmap(angular);
    EXPECT_EQ(b.layout, env_layout::angular);
    EXPECT_EQ(b.width, 9);
    EXPECT_EQ(b.texel_count(), 81);
    EXPECT_EQ(b.texels[40].z, coordinates(4, 4).z);

    // An explicit format must fit the image's shape: a lat-long map is 2:1.
    EXPECT_THROW(load_envmap(angular, "latlong"), error);
    EXPECT_EQ(load_envmap(latlong, "latlong").layout, env_layout::latlong);
}

TEST(envmap, load_cube_cross) {
    // Horizontal cross, cells (column, row): +Y (1, 0); -X (0, 1), +Z (1, 1), +X (2, 1), -Z (3, 1);
    // -Y (1, 2). Each pixel holds (cell id, x, y) with cell id = 4 row + column + 1, so that a
    // texel tells both the cell it came from and where in the file.
    const int n = 8;
    temp_dir dir;
    std::string path = dir.file("cross.exr");
    write_rgb(path, 4 * n, 3 * n, [&](int x, int y) {
        return vec3{float(4 * (y / n) + x / n + 1), float(x), float(y)};
    });
    envmap env = load_envmap(path);
    ASSERT_EQ(env.layout, env_layout::cube);
    ASSERT_EQ(env.width, n);
    ASSERT_EQ(env.texel_count(), 6 * n * n);
    auto cell_id = [](int column, int row) { return float(4 * row + column + 1); };
    struct face_cell {
        const char* name;
        vec3 axis;
        int column, row;
    };
    const face_cell faces[] = {{"+X", {1, 0, 0}, 2, 1},  {"-X", {-1, 0, 0}, 0, 1}, {"+Y", {0, 1, 0}, 1, 0},
                               {"-Y", {0, -1, 0}, 1, 2}, {"+Z", {0, 0, 1}, 1, 1},  {"-Z", {0, 0, -1}, 3, 1}};
    for (int f = 0; f < 6; ++f) {
        const face_cell& c = faces[f];
        EXPECT_EQ(env_radiance(env, c.axis).x, cell_id(c.column, c.row)) << c.name;
        // The whole face, unflipped, in file order.
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                vec3 t = env.texels[size_t((f * n + j) * n + i)];
                ASSERT_EQ(t.y, float(c.column * n + i)) << c.name;
                ASSERT_EQ(t.z, float(c.row * n + j)) << c.name;
            }
    }
    // Across each edge the cross shares, neighbouring directions come from neighbouring pixels
    // of the file: the cross and the OpenGL table agree.
    struct shared_edge {
        vec3 point;        // on the edge, with `along` free in (-1, 1)
        vec3 along, a, b;  // a and b: the two faces' axes
    };
    const shared_edge edges[] = {
        {{0, 1, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},    // +Y above +Z
        {{-1, 0, 1}, {0, 1, 0}, {-1, 0, 0}, {0, 0, 1}},  // -X left of +Z
        {{1, 0, 1}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}},    // +Z left of +X
        {{1, 0, -1}, {0, 1, 0}, {1, 0, 0}, {0, 0, -1}},  // +X left of -Z
        {{0, -1, 1}, {1, 0, 0}, {0, 0, 1}, {0, -1, 0}},  // +Z above -Y
    };
    for (const shared_edge& e : edges)
        for (float s : {-0.7f, 0.1f, 0.55f}) {
            vec3 p = e.point + e.along * s;
            vec3 ta = env_radiance(env, normalize(p + e.a * 1e-3f));
            vec3 tb = env_radiance(env, normalize(p + e.b * 1e-3f));
            EXPECT_NE(ta.x, tb.x);  // two different cells
            EXPECT_EQ(std::abs(ta.y - tb.y) + std::abs(ta.z - tb.z), 1)
                << "pixels (" << ta.y << ", " << ta.z << ") and (" << tb.y << ", " << tb.z << ")";
        }
}

TEST(envmap, load_cube_six_files) {
    const int n = 4;
    temp_dir dir;
    const char* suffixes[] = {"_px", "_nx", "_py", "_ny", "_pz", "_nz"};
    for (int f = 0; f < 6; ++f)
        write_rgb(dir.file(std::string("sky") + suffixes[f] + ".exr"), n, n, [&](int x, int y) {
            return vec3{float(f + 1), float(x), float(y)};
        });
    envmap env = load_envmap(dir.file("sky_px.exr"));
    ASSERT_EQ(env.layout, env_layout::cube);
    ASSERT_EQ(env.width, n);
    ASSERT_EQ(env.texel_count(), 6 * n * n);
    const vec3 axes[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int f = 0; f < 6; ++f) {
        EXPECT_EQ(env_radiance(env, axes[f]).x, float(f + 1)) << suffixes[f];
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                vec3 t = env.texels[size_t((f * n + j) * n + i)];
                EXPECT_TRUE(same(t, {float(f + 1), float(i), float(j)})) << suffixes[f] << str(t);
            }
    }
}

TEST(envmap, load_intensity_and_negative_texels) {
    temp_dir dir;
    std::string path = dir.file("map.exr");
    write_rgb(path, 8, 4, [](int x, int y) {
        if (x == 1 && y == 0) return vec3{-1, 2, 3};
        if (x == 5 && y == 2) return vec3{4, 5, -0.25f};
        return vec3{float(x + 1), 1, 0.5f};
    });
    envmap env = load_envmap(path, "auto", 2.5f, 30);
    EXPECT_EQ(env.rotation_deg, 30);
    EXPECT_EQ(env.clamped_texels, 2);
    EXPECT_TRUE(same(env.texels[1], {0, 5, 7.5f})) << str(env.texels[1]);
    EXPECT_TRUE(same(env.texels[2 * 8 + 5], {10, 12.5f, 0})) << str(env.texels[2 * 8 + 5]);
    EXPECT_TRUE(same(env.texels[3 * 8 + 6], {17.5f, 2.5f, 1.25f})) << str(env.texels[3 * 8 + 6]);
    EXPECT_TRUE(same(load_envmap(path).texels[3 * 8 + 6], {7, 1, 0.5f}));
}

// The message of the iblab::error that f throws (empty when it throws none).
template <class F>
std::string error_message(F f) {
    try {
        f();
    } catch (const error& e) {
        return e.what();
    }
    return "";
}

TEST(envmap, load_errors_name_file_and_texel) {
    temp_dir dir;
    std::string nan_file = dir.file("nan.exr"), inf_file = dir.file("inf.exr");
    write_rgb(nan_file, 8, 4, [](int x, int y) { return vec3{1, x == 3 && y == 1 ? NAN : 1.0f, 1}; });
    write_rgb(inf_file, 8, 4, [](int x, int y) { return vec3{x == 6 && y == 2 ? INFINITY : 1.0f, 1, 1}; });
    std::string nan_message = error_message([&] { load_envmap(nan_file); });
    EXPECT_NE(nan_message.find(nan_file), std::string::npos) << nan_message;
    EXPECT_NE(nan_message.find("(3, 1)"), std::string::npos) << nan_message;
    EXPECT_NE(nan_message.find("NaN"), std::string::npos) << nan_message;
    std::string inf_message = error_message([&] { load_envmap(inf_file); });
    EXPECT_NE(inf_message.find(inf_file), std::string::npos) << inf_message;
    EXPECT_NE(inf_message.find("(6, 2)"), std::string::npos) << inf_message;
    EXPECT_NE(inf_message.find("Inf"), std::string::npos) << inf_message;

    // 3:1 is none of the layouts.
    std::string odd = dir.file("odd.exr");
    write_rgb(odd, 12, 4, coordinates);
    std::string odd_message = error_message([&] { load_envmap(odd); });
    EXPECT_NE(odd_message.find(odd), std::string::npos) << odd_message;

    std::string missing = dir.file("missing.exr");
    std::string missing_message = error_message([&] { load_envmap(missing); });
    EXPECT_NE(missing_message.find(missing), std::string::npos) << missing_message;

    EXPECT_THROW(load_envmap(odd, "panorama"), error);
}

// --- the background a camera sees ---

// A map whose texels hold 0.5 + 0.5 * (the oracle's direction of their centre).
envmap direction_map(env_layout layout, int n) {
    envmap env;
    env.layout = layout;
    env.width = layout == env_layout::latlong ? 2 * n : n;
    env.height = n;
    auto encode = [](vec3 d) { return d * 0.5f + vec3(0.5f); };
    int w = env.width, h = env.height;
    for (int f = 0; f < (layout == env_layout::cube ? 6 : 1); ++f)
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                double s = (i + 0.5) / w, t = (j + 0.5) / h;
                switch (layout) {
                    case env_layout::latlong: env.texels.push_back(encode(latlong_direction(s, t))); break;
                    case env_layout::cube: env.texels.push_back(encode(cube_direction(f, s, t))); break;
                    case env_layout::angular: {
                        double a = 2 * s - 1, b = 1 - 2 * t;
                        // outside the disk: never looked up, black
                        env.texels.push_back(std::hypot(a, b) <= 1 ? encode(angular_direction(a, b))
                                                                   : vec3(0));
                        break;
                    }
                }
            }
    return env;
}

// The largest angle from a texel's centre to its corners, bounded for the whole map.
double texel_radius(const envmap& env) {
    switch (env.layout) {
        case env_layout::latlong: return std::hypot(pi_d / env.height, 2 * pi_d / env.width) / 2;
        case env_layout::cube: return std::sqrt(2.0) / env.width;            // 2 / n wide at a face centre
        case env_layout::angular: return std::sqrt(2.0) * pi_d / env.width;  // pi (2 / n) at most
    }
    return 0;
}

// Renders the empty scene with a camera looking along `forward` and checks that every pixel
// decodes to the direction of the ray through its centre (rotated into the map's frame).
void expect_background(const envmap& env, vec3 forward, vec3 up) {
    const int width = 32, height = 24;
    camera cam = look_at({0, 0, 0}, forward, up, 40 * pi / 180);
    scene s = testing::make_scene({}, {}, env, cam, width, height);
    bvh accel(s);
    render_options options;
    options.spp = 4;
    options.quiet = true;
    options.integrator = integrator_type::path;
    render_result result = render(s, accel, options);
    ASSERT_EQ(result.nonfinite_samples, 0u);
    double rotation = double(env.rotation_deg) * pi_d / 180;
    double worst = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            vec3 encoded{result.beauty.at(x, y, 0), result.beauty.at(x, y, 1), result.beauty.at(x, y, 2)};
            vec3 seen = normalize(encoded * 2.0f - vec3(1));
            vec3 ray = camera_direction(s.camera, s.film, float(x) + 0.5f, float(y) + 0.5f);
            // the map's frame: undo a turn of `rotation` counter-clockwise about +Y
            double c = std::cos(rotation), sn = std::sin(rotation);
            double x_ = double(ray.x), z_ = double(ray.z);
            vec3 expected = to_vec3(c * x_ - sn * z_, double(ray.y), sn * x_ + c * z_);
            double footprint = 0;  // the renderer jitters over the pixel
            for (auto [cx, cy] : {std::pair{0, 0}, {1, 0}, {0, 1}, {1, 1}})
                footprint = std::max(
                    footprint,
                    angle_between(ray, camera_direction(s.camera, s.film, float(x + cx), float(y + cy))));
            double error = angle_between(seen, expected);
            worst = std::max(worst, error);
            ASSERT_LE(error, footprint + texel_radius(env) + 1e-4)
                << to_string(env.layout) << " pixel (" << x << ", " << y << ") sees (" << seen.x << ", "
                << seen.y << ", " << seen.z << "), the ray in the map's frame is (" << expected.x << ", "
                << expected.y << ", " << expected.z << ")";
        }
    // Pixel-sized errors at most: a mapping that is a texel off somewhere would still pass above,
    // but a wrong axis or flip would be off by tens of degrees.
    EXPECT_LT(worst, 0.05);
}

void expect_backgrounds(const envmap& env) {
    SCOPED_TRACE(to_string(env.layout));
    {
        SCOPED_TRACE("looking along +X");
        expect_background(env, {1, 0, 0}, {0, 1, 0});
    }
    {
        SCOPED_TRACE("looking along -Z");
        expect_background(env, {0, 0, -1}, {0, 1, 0});
    }
    {
        SCOPED_TRACE("looking along +Y");
        expect_background(env, {0, 1, 0}, {0, 0, -1});
    }
}

TEST(envmap, background_latlong) {
    envmap env = direction_map(env_layout::latlong, 256);
    expect_backgrounds(env);
    env.rotation_deg = 90;
    SCOPED_TRACE("rotated 90 degrees");
    expect_background(env, {0, 0, -1}, {0, 1, 0});
}

TEST(envmap, background_cube) {
    expect_backgrounds(direction_map(env_layout::cube, 128));
}

TEST(envmap, background_angular) {
    expect_backgrounds(direction_map(env_layout::angular, 512));
}

}  // namespace
}  // namespace iblab

TEST(envmap, fast_atan2_matches_libm) {
    iblab::pcg32 rng(5, 6);
    double worst = 0;
    for (int i = 0; i < 1000000; ++i) {
        float y = iblab::to_unit_float(rng.next()) * 2 - 1, x = iblab::to_unit_float(rng.next()) * 2 - 1;
        worst = std::max(worst, std::abs(double(iblab::fast_atan2(y, x)) - std::atan2(double(y), double(x))));
    }
    EXPECT_LT(worst, 4e-7);  // under two float ulps at pi
    // the axes and the seam exactly as libm has them
    for (auto [y, x] :
         {std::pair{0.0f, 1.0f}, {1.0f, 0.0f}, {0.0f, -1.0f}, {-0.0f, -1.0f}, {-1.0f, 0.0f}, {0.0f, 0.0f}})
        EXPECT_EQ(iblab::fast_atan2(y, x), std::atan2(y, x)) << y << ", " << x;
}
