// The α-Hurwicz criterion, paper Eq. 3: H = (1 - α)·lower + α·upper.
#include "aags/hurwicz.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace aags {
namespace {

TEST(Hurwicz, EndpointsAreTheBounds) {
  EXPECT_DOUBLE_EQ(hurwicz(-2.0, 5.0, 0.0), -2.0);  // robust: the lower bound
  EXPECT_DOUBLE_EQ(hurwicz(-2.0, 5.0, 1.0), 5.0);   // optimistic: the upper bound
  EXPECT_DOUBLE_EQ(hurwicz(-2.0, 5.0, 0.25), 0.75 * -2.0 + 0.25 * 5.0);
}

TEST(Hurwicz, ArgmaxSwitchesAtTheHandComputedAttitude) {
  // A: a known payoff [1, 1]; B: an ambiguous one [0, 4]. H_B - H_A = 4α - 1, so B wins
  // for α > 1/4 and A for α < 1/4 (ties go to the first action).
  const std::vector<Interval> bounds{{1.0, 1.0}, {0.0, 4.0}};
  EXPECT_EQ(hurwicz_argmax(bounds, 0.0), 0U);
  EXPECT_EQ(hurwicz_argmax(bounds, 0.24), 0U);
  EXPECT_EQ(hurwicz_argmax(bounds, 0.25), 0U);
  EXPECT_EQ(hurwicz_argmax(bounds, 0.26), 1U);
  EXPECT_EQ(hurwicz_argmax(bounds, 1.0), 1U);
}

TEST(Hurwicz, MonotoneInAlphaForAFixedInterval) {
  double previous = hurwicz(-3.0, 7.0, 0.0);
  for (int i = 1; i <= 100; ++i) {
    const double value = hurwicz(-3.0, 7.0, i / 100.0);
    EXPECT_GT(value, previous);
    previous = value;
  }
}

}  // namespace
}  // namespace aags
