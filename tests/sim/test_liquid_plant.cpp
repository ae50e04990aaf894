#include <gtest/gtest.h>
TEST(LiquidPlant, Placeholder) {}
