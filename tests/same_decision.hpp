#pragma once
// Two decisions are the same search: same action, statistics, stop reason and root bounds
// (every root action's Q⁻, Q⁺, value and count, compared exactly).
#include <cstddef>

#include <gtest/gtest.h>

#include "aags/planners/decision.hpp"

namespace aags::testing {

inline void expect_same_decision(const Decision& a, const Decision& b) {
  EXPECT_EQ(a.action, b.action);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.trajectories, b.trajectories);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
  ASSERT_EQ(a.actions.size(), b.actions.size());
  for (std::size_t i = 0; i < a.actions.size(); ++i) {
    EXPECT_EQ(a.actions[i].lower, b.actions[i].lower);
    EXPECT_EQ(a.actions[i].upper, b.actions[i].upper);
    EXPECT_EQ(a.actions[i].value, b.actions[i].value);
    EXPECT_EQ(a.actions[i].count, b.actions[i].count);
  }
}

}  // namespace aags::testing
