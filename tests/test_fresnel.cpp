// Exact dielectric Fresnel, Snell's law and the mirror direction (CONVENTIONS.md section 3)
// against published values for glass of index 1.5.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "renderer/fresnel.h"
#include "renderer/rng.h"

namespace {

using iblab::vec3;

constexpr float glass_ior = 1.5f;
constexpr float air_to_glass = 1 / glass_ior;  // eta = n1 / n2
constexpr float glass_to_air = glass_ior;
constexpr double tolerance = 1e-5;

// Computed in double so that the test's own rounding stays far below the tolerance.
double radians(double degrees) {
    return degrees * 3.14159265358979323846 / 180;
}
double degrees(double radians) {
    return radians * 180 / 3.14159265358979323846;
}
float cos_deg(double degrees) {
    return float(std::cos(radians(degrees)));
}

// A direction in the xz-plane at `degrees` from +z (the normal), pointing away from the surface.
vec3 direction_at(double degrees) {
    return {float(std::sin(radians(degrees))), 0, float(std::cos(radians(degrees)))};
}

float sin_to(vec3 w, vec3 n) {
    return iblab::length(iblab::cross(w, n));
}

struct random_directions {
    iblab::pcg32 rng{7, 11};
    float uniform() { return iblab::to_unit_float(rng.next()); }
    // Uniform on the sphere (Archimedes: z uniform in [-1, 1]).
    vec3 sphere() {
        float z = 2 * uniform() - 1, phi = 2 * iblab::pi * uniform();
        float r = std::sqrt(std::max(0.0f, 1 - z * z));
        return {r * std::cos(phi), r * std::sin(phi), z};
    }
};

}  // namespace

TEST(fresnel, air_to_glass_published_values) {
    EXPECT_NEAR(iblab::fresnel_dielectric(cos_deg(0), air_to_glass), 0.04, tolerance);
    EXPECT_NEAR(iblab::fresnel_dielectric(cos_deg(45), air_to_glass), 0.050240, tolerance);
    EXPECT_NEAR(iblab::fresnel_dielectric(cos_deg(56.31), air_to_glass), 0.073964, tolerance);
    EXPECT_NEAR(iblab::fresnel_dielectric(cos_deg(60), air_to_glass), 0.089187, tolerance);
    EXPECT_NEAR(iblab::fresnel_dielectric(cos_deg(80), air_to_glass), 0.387704, tolerance);
}

TEST(fresnel, glass_to_air_published_values) {
    EXPECT_NEAR(iblab::fresnel_dielectric(cos_deg(10), glass_to_air), 0.040083, tolerance);
    EXPECT_NEAR(iblab::fresnel_dielectric(cos_deg(30), glass_to_air), 0.055190, tolerance);
    EXPECT_NEAR(iblab::fresnel_dielectric(cos_deg(40), glass_to_air), 0.245291, tolerance);
}

TEST(fresnel, total_internal_reflection_past_critical_angle) {
    // Critical angle asin(1 / 1.5) = 41.8103 degrees.
    for (double angle : {41.82, 60.0, 89.0}) {
        SCOPED_TRACE(angle);
        EXPECT_EQ(iblab::fresnel_dielectric(cos_deg(angle), glass_to_air), 1.0f);
        EXPECT_FALSE(iblab::cos_transmitted(cos_deg(angle), glass_to_air).has_value());
        EXPECT_FALSE(iblab::refract(direction_at(angle), {0, 0, 1}, glass_to_air).has_value());
    }
    // Just below the critical angle light still gets through.
    EXPECT_LT(iblab::fresnel_dielectric(cos_deg(41.80), glass_to_air), 1.0f);
    EXPECT_TRUE(iblab::cos_transmitted(cos_deg(41.80), glass_to_air).has_value());
    EXPECT_TRUE(iblab::refract(direction_at(41.80), {0, 0, 1}, glass_to_air).has_value());
}

TEST(fresnel, refracted_angle_air_to_glass) {
    // asin(sin 45 / 1.5) = 28.1255 degrees.
    constexpr double expected = 28.1255, tolerance_deg = 1e-3;
    std::optional<float> cos_t = iblab::cos_transmitted(cos_deg(45), air_to_glass);
    ASSERT_TRUE(cos_t.has_value());
    EXPECT_NEAR(degrees(std::acos(double(*cos_t))), expected, tolerance_deg);

    std::optional<vec3> wt = iblab::refract(direction_at(45), {0, 0, 1}, air_to_glass);
    ASSERT_TRUE(wt.has_value());
    // The transmitted ray goes down into the glass, on the far side of the normal from wo.
    EXPECT_LT(wt->z, 0);
    EXPECT_LT(wt->x, 0);
    EXPECT_NEAR(degrees(std::acos(double(-wt->z))), expected, tolerance_deg);
    EXPECT_NEAR(iblab::length(*wt), 1.0f, 1e-6f);
}

TEST(fresnel, refract_is_unit_length) {
    for (float eta : {air_to_glass, glass_to_air, 1 / 1.33f}) {
        for (double angle = 0; angle < 90; angle += 7.5) {
            std::optional<vec3> wt = iblab::refract(direction_at(angle), {0, 0, 1}, eta);
            if (!wt) continue;  // total internal reflection, tested above
            EXPECT_NEAR(iblab::length(*wt), 1.0f, 1e-6f) << "eta " << eta << ", " << angle << " deg";
        }
    }
}

TEST(fresnel, reflect_mirrors_about_the_normal) {
    vec3 n = iblab::normalize(vec3{0.2f, -0.3f, 0.9f});
    vec3 wo = iblab::normalize(vec3{-0.5f, 0.4f, 0.6f});
    vec3 wr = iblab::reflect(wo, n);
    // Same angle to the normal, and wo + wr lies along n (the tangential parts cancel).
    EXPECT_NEAR(iblab::dot(wr, n), iblab::dot(wo, n), 1e-6f);
    EXPECT_NEAR(iblab::length(wr), 1.0f, 1e-6f);
    vec3 sum = wo + wr;
    EXPECT_NEAR(iblab::length(iblab::cross(sum, n)), 0.0f, 1e-6f);
    // Reflecting twice gives wo back.
    vec3 back = iblab::reflect(wr, n);
    EXPECT_NEAR(back.x, wo.x, 1e-6f);
    EXPECT_NEAR(back.y, wo.y, 1e-6f);
    EXPECT_NEAR(back.z, wo.z, 1e-6f);
    // The plain case: 45 degrees about +z.
    vec3 w45 = iblab::reflect(direction_at(45), {0, 0, 1});
    EXPECT_NEAR(w45.x, -direction_at(45).x, 1e-6f);
    EXPECT_NEAR(w45.z, direction_at(45).z, 1e-6f);
}

TEST(fresnel, snell_law_for_random_directions) {
    random_directions random;
    int refracted = 0;
    for (int i = 0; i < 1000; ++i) {
        vec3 n = random.sphere(), wo = random.sphere();
        if (iblab::dot(wo, n) < 0) wo = -wo;  // wo on n's side, as refract() expects
        if (iblab::dot(wo, n) < 1e-3f) continue;
        float eta = (i % 2 == 0) ? air_to_glass : glass_to_air;
        std::optional<vec3> wt = iblab::refract(wo, n, eta);
        float sin_i = sin_to(wo, n);
        if (!wt) {
            EXPECT_GE(eta * sin_i, 1 - 1e-5f);
            continue;
        }
        ++refracted;
        // n1 sin i = n2 sin t, i.e. eta sin i = sin t.
        EXPECT_NEAR(eta * sin_i, sin_to(*wt, n), 2e-5f);
        // Across the interface, in the plane of incidence, on the far side of the normal.
        EXPECT_LT(iblab::dot(*wt, n), 0);
        EXPECT_NEAR(iblab::dot(*wt, iblab::normalize(iblab::cross(wo, n))), 0.0f, 2e-5f);
        vec3 tangent_o = wo - iblab::dot(wo, n) * n, tangent_t = *wt - iblab::dot(*wt, n) * n;
        EXPECT_LE(iblab::dot(tangent_o, tangent_t), 0);
    }
    EXPECT_GT(refracted, 500);
}

TEST(fresnel, energy_bounds_and_grazing_limit) {
    for (float eta : {air_to_glass, glass_to_air}) {
        float previous = 0;
        for (int i = 0; i <= 900; ++i) {
            double angle = i * 0.1;
            float f = iblab::fresnel_dielectric(cos_deg(angle), eta);
            EXPECT_GE(f, 0.0f) << angle;
            EXPECT_LE(f, 1.0f) << angle;
            // Past Brewster's angle the unpolarized reflectance only grows towards grazing.
            if (angle > 57) {
                EXPECT_GE(f, previous - 1e-6f) << angle;
            }
            previous = f;
        }
        EXPECT_NEAR(iblab::fresnel_dielectric(0, eta), 1.0f, 1e-6f);
        // 1 - F shrinks in proportion to cos i near grazing (0.904, 0.990, 0.999 air to glass).
        EXPECT_GT(iblab::fresnel_dielectric(cos_deg(89.9), eta), 0.98f);
        EXPECT_GT(iblab::fresnel_dielectric(cos_deg(89.99), eta), 0.998f);
    }
}
