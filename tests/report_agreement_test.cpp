// aags report's agreement of first decisions (--reference) and its pairing by a key
// (--pair-by) on hand-made records whose results are computed by hand below.
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/experiment/report.hpp"

namespace {

using aags::experiment::ReportOptions;
using aags::experiment::summarize;
using nlohmann::json;
using testing::HasSubstr;

constexpr double z2 = 1.959963984540054 * 1.959963984540054;

TEST(WilsonInterval, EqualsTheHandComputation) {
  // 3 of 5: p = 0.6, z²/n = 0.768292, centre = (0.6 + 0.384146) / 1.768292 = 0.556552,
  // half = 1.959964 / 1.768292 · sqrt(0.048 + 0.038415) = 0.325827.
  const auto a = aags::experiment::wilson_interval(3, 5);
  EXPECT_DOUBLE_EQ(a.mean, 0.6);
  EXPECT_NEAR(a.low, 0.230724, 1e-6);
  EXPECT_NEAR(a.high, 0.882379, 1e-6);
  // 8 of 10: centre 0.716740, half 0.226578.
  const auto b = aags::experiment::wilson_interval(8, 10);
  EXPECT_NEAR(b.low, 0.490162, 1e-6);
  EXPECT_NEAR(b.high, 0.943318, 1e-6);
  // The closed forms at the ends: 0 of n gives [0, z²/(n + z²)], n of n [n/(n + z²), 1]
  // (where p ± z·sqrt(p(1-p)/n) would collapse to a point).
  const auto none = aags::experiment::wilson_interval(0, 10);
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, z2 / (10 + z2), 1e-12);
  const auto all = aags::experiment::wilson_interval(10, 10);
  EXPECT_NEAR(all.low, 10 / (10 + z2), 1e-12);
  EXPECT_DOUBLE_EQ(all.high, 1.0);
  // Symmetry: the interval of n - k is the mirror image of that of k.
  const auto c = aags::experiment::wilson_interval(2, 5);
  EXPECT_NEAR(c.low, 1.0 - a.high, 1e-12);
  EXPECT_NEAR(c.high, 1.0 - a.low, 1e-12);
}

TEST(ChanceAgreement, IsTheSumOfTheProductsOfTheMarginalFrequencies) {
  // a: 0 once, 1 twice, 2 once, 3 once; b: 0 three times, 1 once, 2 once (n = 5):
  // (1·3 + 2·1 + 1·1 + 1·0) / 25 = 6/25.
  const std::vector<std::int64_t> a = {0, 1, 1, 2, 3}, b = {0, 0, 1, 2, 0};
  EXPECT_DOUBLE_EQ(aags::experiment::chance_agreement(a, b), 6.0 / 25.0);
  EXPECT_DOUBLE_EQ(aags::experiment::chance_agreement(b, b), 11.0 / 25.0);  // (9 + 1 + 1) / 25
  const std::vector<std::int64_t> same = {4, 4, 4};
  EXPECT_DOUBLE_EQ(aags::experiment::chance_agreement(same, same), 1.0);
}

json decision_record(const std::string& label, int trial, int action, double reward = 0.0, json params = json::object()) {
  return {{"label", label},
          {"planner", "aags"},
          {"trial", trial},
          {"params", params},
          {"total_reward", reward},
          {"reef_steps", 0},
          {"decision_seconds", {{"median", 0.001}}},
          {"samples", {{"per_decision_mean", 100.0}}},
          {"decision", {{"action", action}}}};
}

json decisions_config() {
  return {{"env", "sailing"},
          {"trials", 5},
          {"steps", 1},
          {"mode", "decisions"},
          {"planners",
           {{{"label", "REF"}, {"planner", "uct"}},
            {{"label", "A"}, {"planner", "aags"}},
            {{"label", "B"}, {"planner", "gbop"}},
            {{"label", "none"}, {"planner", "aags"}}}}};
}

// REF's first actions on trials 0..4: 0, 0, 1, 2, 0; A's: 0, 1, 1, 2, 3 (equal on trials 0,
// 2, 3); B's on trials 0..3 only: 1, 1, 1, 1 (equal on trial 2); "none" has no records.
std::vector<json> decision_records() {
  std::vector<json> records;
  const int ref[5] = {0, 0, 1, 2, 0}, a[5] = {0, 1, 1, 2, 3};
  for (int t = 0; t < 5; ++t) records.push_back(decision_record("REF", t, ref[t]));
  for (int t = 0; t < 5; ++t) records.push_back(decision_record("A", t, a[t]));
  for (int t = 0; t < 4; ++t) records.push_back(decision_record("B", t, 1));
  return records;
}

TEST(Agreement, EqualsTheHandComputation) {
  ReportOptions options;
  options.reference = "REF";
  const auto report = summarize(decisions_config(), decision_records(), options);
  ASSERT_EQ(report.reference, std::optional<std::string>("REF"));
  ASSERT_EQ(report.entries.size(), 4u);
  const auto& ref = *report.entries[0].agreement;
  EXPECT_EQ(ref.compared, 5u);
  EXPECT_EQ(ref.agreed, 5u);
  EXPECT_DOUBLE_EQ(ref.chance, 11.0 / 25.0);  // a chooser with REF's frequencies against REF
  EXPECT_DOUBLE_EQ(ref.kappa, 1.0);
  const auto& a = *report.entries[1].agreement;
  EXPECT_EQ(a.compared, 5u);
  EXPECT_EQ(a.agreed, 3u);
  EXPECT_DOUBLE_EQ(a.rate.mean, 0.6);
  EXPECT_NEAR(a.rate.low, 0.230724, 1e-6);  // the Wilson interval of 3 of 5 (above)
  EXPECT_NEAR(a.rate.high, 0.882379, 1e-6);
  EXPECT_DOUBLE_EQ(a.chance, 6.0 / 25.0);
  EXPECT_NEAR(a.kappa, (0.6 - 0.24) / 0.76, 1e-12);
  // B over the 4 trials it ran: agreed on trial 2; B always 1, REF chose 1 on 1 of 4.
  const auto& b = *report.entries[2].agreement;
  EXPECT_EQ(b.compared, 4u);
  EXPECT_EQ(b.agreed, 1u);
  EXPECT_DOUBLE_EQ(b.chance, 0.25);
  EXPECT_DOUBLE_EQ(b.kappa, 0.0);  // no better than chance
  EXPECT_NEAR(b.rate.low, 0.045587, 1e-6);
  EXPECT_NEAR(b.rate.high, 0.699358, 1e-6);
  EXPECT_FALSE(report.entries[3].agreement);

  // The CSV gets the agreement columns after the others; the table its three columns.
  const std::string csv = aags::experiment::format_csv(report);
  EXPECT_THAT(csv, HasSubstr(",h_margin,vacuous_fraction,interval_width,reference,compared,agreed,agreement,agreement_low,"
                             "agreement_high,chance,kappa\n"));
  EXPECT_THAT(csv, HasSubstr(",\"REF\",5,3,0.59999999999999998,0.2307242812760"));
  EXPECT_THAT(csv, HasSubstr(",\"REF\",4,1,0.25,0.04558726080970"));
  const std::string table = aags::experiment::format_table(report);
  EXPECT_THAT(table, HasSubstr("agreement with REF [95% CI]"));
  EXPECT_THAT(table, HasSubstr("0.600 [0.231, 0.882] (3/5)"));
  EXPECT_THAT(table, testing::ContainsRegex(R"(0\.250 \[0\.046, 0\.699\] \(1/4\) +0\.250 +0\.000)"));
  // Without a reference the CSV keeps its columns.
  const std::string plain = aags::experiment::format_csv(summarize(decisions_config(), decision_records(), ReportOptions{}));
  EXPECT_THAT(plain.substr(0, plain.find('\n')), testing::EndsWith(",h_margin,vacuous_fraction,interval_width"));
}

TEST(Agreement, ErrorsNameTheValueAndWhatIsAllowed) {
  ReportOptions options;
  options.reference = "RFE";
  options.reference_field = "--reference";
  try {
    summarize(decisions_config(), decision_records(), options);
    FAIL() << "an unknown reference was accepted";
  } catch (const aags::InvalidArgument& error) {
    EXPECT_THAT(error.what(), HasSubstr("--reference = RFE is invalid: expected the label of an entry: \"REF\", \"A\", "
                                        "\"B\", \"none\" (did you mean \"REF\"?)"));
  }
  // A study of whole episodes has no first decisions in its records.
  json episodes = decisions_config();
  episodes.erase("mode");
  options.reference = "REF";
  try {
    summarize(episodes, decision_records(), options);
    FAIL() << "a reference on an episodes study was accepted";
  } catch (const aags::InvalidArgument& error) {
    EXPECT_THAT(error.what(), HasSubstr("--reference = REF is invalid: the agreement of first decisions needs a study "
                                        "run with \"mode\": \"decisions\""));
  }
}

// A study swept over budget: UCT at 10 and 20 (labels of the sweep), AAGS at 10 and 20, and
// GBOP without budget in its config params but budget 20 in its records' resolved params.
json budget_config() {
  return {{"env", "sailing"},
          {"trials", 2},
          {"planners",
           {{{"label", "UCT budget=10"}, {"planner", "uct"}, {"params", {{"budget", 10}}}},
            {{"label", "UCT budget=20"}, {"planner", "uct"}, {"params", {{"budget", 20}}}},
            {{"label", "AAGS b=10"}, {"planner", "aags"}, {"params", {{"budget", 10}}}},
            {{"label", "AAGS b=20"}, {"planner", "aags"}, {"params", {{"budget", 20}}}},
            {{"label", "GBOP"}, {"planner", "gbop"}, {"params", json::object()}}}}};
}

// Rewards on trials 0, 1: UCT 10: 1, 2; UCT 20: 5, 7; AAGS 10: 4, 4 (differences to UCT 10:
// 3, 2, mean 2.5); AAGS 20: 6, 10 (to UCT 20: 1, 3, mean 2); GBOP: 0, 0 (to UCT 20: -5, -7,
// mean -6).
std::vector<json> budget_records() {
  std::vector<json> records;
  const auto add = [&](const std::string& label, int budget, double r0, double r1) {
    records.push_back(decision_record(label, 0, 0, r0, {{"budget", budget}, {"seed", 1}}));
    records.push_back(decision_record(label, 1, 0, r1, {{"budget", budget}, {"seed", 2}}));
  };
  add("UCT budget=10", 10, 1, 2);
  add("UCT budget=20", 20, 5, 7);
  add("AAGS b=10", 10, 4, 4);
  add("AAGS b=20", 20, 6, 10);
  add("GBOP", 20, 0, 0);
  return records;
}

TEST(PairBy, EachEntryMeetsTheBaselineOfItsValue) {
  ReportOptions options;
  options.baseline = "UCT";
  options.pair_by = "budget";
  const auto report = summarize(budget_config(), budget_records(), options);
  EXPECT_EQ(report.baseline, std::optional<std::string>("UCT"));
  EXPECT_EQ(report.pair_by, std::optional<std::string>("budget"));
  const std::vector<std::string> baselines = {"UCT budget=10", "UCT budget=20", "UCT budget=10", "UCT budget=20",
                                              "UCT budget=20"};
  const std::vector<double> reward_difference = {0.0, 0.0, 2.5, 2.0, -6.0};
  for (std::size_t j = 0; j < 5; ++j) {
    const auto& e = report.entries[j];
    ASSERT_TRUE(e.baseline) << e.label;
    EXPECT_EQ(*e.baseline, baselines[j]) << e.label;
    EXPECT_EQ(e.paired, 2u);
    EXPECT_DOUBLE_EQ(e.reward_difference->mean, reward_difference[j]) << e.label;
  }
  // The default baseline is the group of the first uct entry ("UCT budget=10" -> "UCT").
  options.baseline.reset();
  const auto by_default = summarize(budget_config(), budget_records(), options);
  EXPECT_EQ(by_default.baseline, std::optional<std::string>("UCT"));
  EXPECT_DOUBLE_EQ(by_default.entries[2].reward_difference->mean, 2.5);
  // A group named with the key's placeholder: "AAGS b={budget}".
  options.baseline = "AAGS b={budget}";
  const auto placeholder = summarize(budget_config(), budget_records(), options);
  EXPECT_EQ(*placeholder.entries[0].baseline, "AAGS b=10");
  EXPECT_DOUBLE_EQ(placeholder.entries[0].reward_difference->mean, -2.5);
  EXPECT_DOUBLE_EQ(placeholder.entries[4].reward_difference->mean, -8.0);  // GBOP 0, 0 vs 6, 10
  // One entry as the baseline: only the entries of its value are compared.
  options.baseline = "UCT budget=10";
  const auto single = summarize(budget_config(), budget_records(), options);
  EXPECT_DOUBLE_EQ(single.entries[2].reward_difference->mean, 2.5);
  EXPECT_FALSE(single.entries[3].baseline);
  EXPECT_FALSE(single.entries[3].reward_difference);
  EXPECT_EQ(single.entries[3].paired, 0u);
  // The CSV's baseline column is each entry's own baseline.
  const std::string csv = aags::experiment::format_csv(report);
  EXPECT_THAT(csv, HasSubstr("\"AAGS b=10\",aags,2,4,4,4,0,0,0,\"UCT budget=10\",2,2.5,"));
  EXPECT_THAT(csv, HasSubstr("\"GBOP\",gbop,2,0,0,0,0,0,0,\"UCT budget=20\",2,-6,"));
  EXPECT_THAT(aags::experiment::format_table(report), HasSubstr("reward - UCT (same budget)"));
}

TEST(PairBy, ErrorsNameTheValueAndWhatIsAllowed) {
  ReportOptions options;
  options.baseline = "UCT";
  options.pair_by = "budgt";
  options.baseline_field = "--baseline";
  options.pair_by_field = "--pair-by";
  try {
    summarize(budget_config(), budget_records(), options);
    FAIL() << "an unknown key was accepted";
  } catch (const aags::InvalidArgument& error) {
    EXPECT_THAT(error.what(), HasSubstr("--pair-by = budgt is invalid: no entry has this key in its params; the "
                                        "entries' keys: budget (did you mean \"budget\"?)"));
  }
  options.pair_by = "budget";
  options.baseline = "UTC";
  try {
    summarize(budget_config(), budget_records(), options);
    FAIL() << "an unknown baseline group was accepted";
  } catch (const aags::InvalidArgument& error) {
    EXPECT_THAT(error.what(), HasSubstr("--baseline = UTC is invalid: expected the label of an entry with budget in its "
                                        "params, or the label of a sweep over budget"));
    EXPECT_THAT(error.what(), HasSubstr("\"UCT budget=10\", \"UCT budget=20\", \"AAGS b=10\""));
  }
  // Two baseline entries with the same value: "UCT" itself at budget 10 beside the sweep's.
  json config = budget_config();
  config["planners"].push_back({{"label", "UCT"}, {"planner", "uct"}, {"params", {{"budget", 10}}}});
  std::vector<json> records = budget_records();
  options.baseline = "UCT";
  try {
    summarize(config, records, options);
    FAIL() << "an ambiguous baseline was accepted";
  } catch (const aags::InvalidArgument& error) {
    EXPECT_THAT(error.what(), HasSubstr("--baseline = UCT is invalid: with --pair-by budget it names entries \"UCT "
                                        "budget=10\" and \"UCT\", both with budget = 10"));
  }
}

}  // namespace
