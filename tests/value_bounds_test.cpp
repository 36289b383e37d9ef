// The value range of the planners (include/aags/planners/value_bounds.hpp): R/(1-γ) from
// the reward bounds, overlapped with a range declared by the model (value_bounds()) or by
// the planner's config (the key "value_bounds"); the messages of every refusal; and that
// AAGS, GBOP and UCT start every unsampled action from the range in use.
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"
#include "aags/planners/value_bounds.hpp"
#include "test_models.hpp"

namespace aags {
namespace {

using testing::WindyCorridor;

// The windy corridor (test_models.hpp) pays −1 per step and +10 once, on reaching the
// terminal goal: R/(1-γ) = [−20, 200] at γ = 0.95, while no return exceeds 10 and none is
// (R_min/(1-γ) is -19.999999999999982 in doubles, so the overlap with a declared -20 is that.)
// below −1/(1-γ) = −20. A model that says so.
class DeclaringCorridor : public WindyCorridor {
 public:
  explicit DeclaringCorridor(std::optional<ValueBounds> declared) : declared_(declared) {}
  std::optional<ValueBounds> value_bounds() const { return declared_; }

 private:
  std::optional<ValueBounds> declared_;
};

// A model declaring a plain ValueBounds (not an optional).
struct PlainDeclaringCorridor : WindyCorridor {
  ValueBounds value_bounds() const { return {-20.0, 10.0}; }
};

std::string message_of(const auto& call) {
  try {
    call();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ValueBounds, WithoutADeclarationTheRangeIsRewardsOverOneMinusGamma) {
  const Interval v = value_range(RewardBounds{-1.0, 10.0}, 0.95, std::nullopt);
  EXPECT_NEAR(v.lower, -20.0, 1e-12);
  EXPECT_NEAR(v.upper, 200.0, 1e-12);
}

TEST(ValueBounds, ADeclarationIsOverlappedWithTheRewardRange) {
  // Inside R/(1-γ): the declaration itself.
  Interval v = value_range(RewardBounds{-1.0, 10.0}, 0.95, ValueBounds{-20.0, 10.0});
  EXPECT_NEAR(v.lower, -20.0, 1e-12);
  EXPECT_DOUBLE_EQ(v.upper, 10.0);
  // Wider on one side: R/(1-γ) bounds that side (both ranges hold, so their overlap does).
  v = value_range(RewardBounds{-1.0, 10.0}, 0.95, ValueBounds{-100.0, 50.0});
  EXPECT_NEAR(v.lower, -20.0, 1e-12);
  EXPECT_DOUBLE_EQ(v.upper, 50.0);
  // Touching at one point: a single value.
  v = value_range(RewardBounds{0.0, 1.0}, 0.5, ValueBounds{2.0, 3.0});
  EXPECT_DOUBLE_EQ(v.lower, 2.0);
  EXPECT_DOUBLE_EQ(v.upper, 2.0);
}

TEST(ValueBounds, RefusalsNameTheKeyTheValueAndWhatIsAllowed) {
  EXPECT_EQ(message_of([] { value_range(RewardBounds{0.0, 1.0}, 0.5, ValueBounds{3.0, 4.0}); }),
            "value_bounds = [3, 4] is invalid: must overlap R/(1-gamma) = [0, 2] of reward_bounds (0, 1) at gamma 0.5");
  EXPECT_EQ(message_of([] { value_range(RewardBounds{0.0, 1.0}, 0.5, ValueBounds{1.0, 1.0}); }),
            "value_bounds = [1, 1] is invalid: must be finite numbers [V_min, V_max] with V_min < V_max");
  EXPECT_EQ(message_of([] { value_range(RewardBounds{0.0, 1.0}, 0.5, ValueBounds{0.0, INFINITY}); }),
            "value_bounds = [0, inf] is invalid: must be finite numbers [V_min, V_max] with V_min < V_max");
}

TEST(ValueBounds, TheConfigKeyReadsNullOrAPairAndRefusesAnythingElse) {
  EXPECT_FALSE(AagsConfig::from_json(nlohmann::json::object()).value_bounds.has_value());
  EXPECT_FALSE(UctConfig::from_json({{"value_bounds", nullptr}}).value_bounds.has_value());
  const GbopConfig gbop = GbopConfig::from_json({{"value_bounds", {-20, 10}}});
  ASSERT_TRUE(gbop.value_bounds.has_value());
  EXPECT_EQ(*gbop.value_bounds, (ValueBounds{-20.0, 10.0}));
  EXPECT_EQ(gbop.to_json().at("value_bounds"), nlohmann::json({-20.0, 10.0}));
  EXPECT_TRUE(AagsConfig{}.to_json().at("value_bounds").is_null());
  EXPECT_EQ(message_of([] { AagsConfig::from_json({{"value_bounds", {10, -20}}}); }),
            "aags config: value_bounds = [10, -20] is invalid: must be finite numbers [V_min, V_max] with V_min < V_max");
  EXPECT_EQ(message_of([] { UctConfig::from_json({{"value_bounds", "wide"}}); }),
            "uct config: value_bounds = \"wide\" is invalid: expected null or [V_min, V_max], two numbers");
  EXPECT_EQ(message_of([] { GbopConfig::from_json({{"value_bounds", {1, 2, 3}}}); }),
            "gbop config: value_bounds = [1,2,3] is invalid: expected null or [V_min, V_max], two numbers");
}

// Budget 1 samples one root action; the other is unsampled, so its [Q⁻, Q⁺] is the range in
// use (AAGS: the vacuous belief function; GBOP: no samples, [V_min, V_max]).
template <class Planner, class Model, class Config>
Interval unsampled_root_bounds(const Model& model, Config config) {
  config.budget = 1;
  Planner planner(model, config);
  const Decision d = planner.plan(0);
  for (const ActionStatistics& a : d.actions) {
    if (a.count == 0) return {a.lower, a.upper};
  }
  ADD_FAILURE() << "both root actions were sampled";
  return {};
}

TEST(ValueBounds, EveryPlannerStartsFromTheDeclaredRange) {
  const DeclaringCorridor declares(ValueBounds{-20.0, 10.0});
  const DeclaringCorridor declares_nothing(std::nullopt);
  const PlainDeclaringCorridor plain;

  Interval q = unsampled_root_bounds<AagsPlanner<DeclaringCorridor>>(declares, AagsConfig{});
  EXPECT_NEAR(q.lower, -20.0, 1e-12);
  EXPECT_DOUBLE_EQ(q.upper, 10.0);
  q = unsampled_root_bounds<GbopPlanner<PlainDeclaringCorridor>>(plain, GbopConfig{});
  EXPECT_NEAR(q.lower, -20.0, 1e-12);
  EXPECT_DOUBLE_EQ(q.upper, 10.0);
  // No declaration: R/(1-γ).
  q = unsampled_root_bounds<AagsPlanner<DeclaringCorridor>>(declares_nothing, AagsConfig{});
  EXPECT_NEAR(q.lower, -20.0, 1e-12);
  EXPECT_NEAR(q.upper, 200.0, 1e-12);
  // The config's key overrides the model's declaration (and is overlapped with R/(1-γ)).
  AagsConfig config;
  config.value_bounds = ValueBounds{-30.0, 5.0};
  q = unsampled_root_bounds<AagsPlanner<DeclaringCorridor>>(declares, config);
  EXPECT_NEAR(q.lower, -20.0, 1e-12);
  EXPECT_DOUBLE_EQ(q.upper, 5.0);

  // UCT has no bounds; its h_margin is a share of V_max - V_min, which the range sets.
  UctConfig uct;
  uct.budget = 200;
  uct.seed = 1;
  UctPlanner<DeclaringCorridor> narrow(declares, uct);
  UctPlanner<DeclaringCorridor> wide(declares_nothing, uct);
  const Decision a = narrow.plan(0), b = wide.plan(0);
  EXPECT_EQ(a.action, b.action);  // the same search: UCT's tree does not use the range
  EXPECT_NEAR(a.diagnostics.h_margin * 30.0, b.diagnostics.h_margin * 220.0, 1e-9);
}

TEST(ValueBounds, AModelDeclaringARangeThatContradictsItsRewardsIsRefused) {
  const DeclaringCorridor contradicts(ValueBounds{300.0, 400.0});
  EXPECT_EQ(message_of([&] { AagsPlanner<DeclaringCorridor>(contradicts, AagsConfig{}); }),
            "value_bounds = [300, 400] is invalid: must overlap R/(1-gamma) = [-20, 200] of reward_bounds (-1, 10) "
            "at gamma 0.95");
}

}  // namespace
}  // namespace aags
