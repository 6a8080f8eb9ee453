// Schlick's approximation against the values the lecture's shader gives.
#include <gtest/gtest.h>

#include "approx/fresnel_schlick.h"

namespace iblab {
namespace {

float radians(float degrees) {
    return degrees * pi / 180;
}

TEST(fresnel_schlick, air_to_glass_published_values) {
    float eta = 1 / 1.5f;
    EXPECT_NEAR(fresnel_schlick(1, eta), 0.04, 1e-6);
    EXPECT_NEAR(fresnel_schlick(std::cos(radians(45)), eta), 0.042069, 1e-5);
    EXPECT_NEAR(fresnel_schlick(std::cos(radians(60)), eta), 0.07, 1e-5);
    EXPECT_NEAR(fresnel_schlick(std::cos(radians(80)), eta), 0.40991, 1e-5);
    EXPECT_NEAR(fresnel_schlick(0, eta), 1, 1e-6);
}

TEST(fresnel_schlick, glass_to_air_uses_the_transmitted_angle) {
    float eta = 1.5f;
    float cos_i = std::cos(radians(30));
    float cos_t = *cos_transmitted(cos_i, eta);
    float f = 0.04f;
    EXPECT_NEAR(fresnel_schlick(cos_i, eta), f + (1 - f) * std::pow(1 - cos_t, 5.0f), 1e-6);
    // total internal reflection past 41.81 degrees
    EXPECT_EQ(fresnel_schlick(std::cos(radians(41.9f)), eta), 1.0f);
    EXPECT_EQ(fresnel_schlick(std::cos(radians(70)), eta), 1.0f);
    EXPECT_LT(fresnel_schlick(std::cos(radians(41.7f)), eta), 1.0f);
}

TEST(fresnel_schlick, the_lectures_power_10) {
    EXPECT_NEAR(fresnel_schlick(std::cos(radians(60)), 1 / 1.5f, 10), 0.04 + 0.96 * std::pow(0.5, 10), 1e-6);
}

}  // namespace
}  // namespace iblab
