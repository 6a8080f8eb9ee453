#include <gtest/gtest.h>

#include "renderer/rng.h"

TEST(rng, to_unit_float_stays_below_one) { EXPECT_LT(iblab::to_unit_float(0xffffffffu), 1.0f); }
