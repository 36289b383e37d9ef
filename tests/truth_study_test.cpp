// Regret and score in the records of real studies on textbook environments (truth.hpp,
// docs/EXPERIMENTS.md "Planning quality: the truth suite"): every record of an explicit
// model carries them, they agree with an independent aags::solve of the same model and with
// the episode's own rewards (its trace), the score's 1 and 0 are where they must be, records
// do not depend on the thread count, and a study on sailing gains no field.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/env/factory.hpp"
#include "aags/env/finite_mdp.hpp"
#include "aags/experiment/runner.hpp"
#include "aags/experiment/study.hpp"
#include "aags/experiment/truth.hpp"
#include "aags/solve.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

class TruthStudy : public testing::Test {
 protected:
  TruthStudy() : root_(fs::temp_directory_path() / ("aags_truth_study_" + std::to_string(::getpid()))) {
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  ~TruthStudy() override { fs::remove_all(root_); }

  std::vector<json> run(const json& input, const std::string& name, int threads = 2, bool record_episodes = false) {
    const auto config = aags::experiment::StudyConfig::from_json(input);
    aags::experiment::RunOptions options;
    options.out_dir = root_ / name;
    options.threads = threads;
    options.progress = false;
    options.record_episodes = record_episodes;
    aags::experiment::run_study(config, options);
    return aags::experiment::read_trials(options.out_dir);
  }
  fs::path root_;
};

aags::FiniteMdp textbook(const std::string& env, const json& config) {
  return std::get<aags::FiniteMdp>(aags::make_env(env, config));
}

// The gambler of Sutton & Barto (Example 4.3) with goal 8 from capital 3: stakes 1..3,
// rewards in [0, 1]; several stakes are far from optimal, so small budgets choose some.
const json kGambler = {{"goal", 8}, {"p_heads", 0.4}, {"start", 3}};

TEST_F(TruthStudy, DecisionRecordsCarryTheRegretOfAnIndependentSolve) {
  const json input = {
      {"env", "gambler"},
      {"env_config", kGambler},
      {"trials", 6},
      {"mode", "decisions"},
      {"master_seed", 5},
      {"gamma", 0.9},
      {"planners",
       {{{"label", "UCT b={budget}"}, {"planner", "uct"}, {"params", {{"horizon", 10}}}, {"sweep", {{"budget", {3, 2000}}}}},
        {{"label", "AAGS"}, {"planner", "aags"}, {"params", {{"budget", 20}, {"horizon", 10}}}}}}};
  const std::vector<json> records = run(input, "gambler");
  ASSERT_EQ(records.size(), 18u);
  aags::SolveOptions options;
  options.gamma = 0.9;
  const aags::FiniteMdp model = textbook("gambler", kGambler);
  const aags::Solution truth = aags::solve(model, model.initial_state(), options);
  const double range = (model.reward_bounds().max - model.reward_bounds().min) / (1.0 - 0.9);
  std::map<std::string, std::set<int>> chosen;
  for (const json& r : records) {
    const int action = r.at("decision").at("action").get<int>();
    chosen[r.at("label")].insert(action);
    std::size_t k = 0;
    while (truth.actions.at(k) != action) ++k;
    EXPECT_DOUBLE_EQ(r.at("v_star").get<double>(), truth.value);
    EXPECT_DOUBLE_EQ(r.at("q_star").get<double>(), truth.q[k]);
    EXPECT_DOUBLE_EQ(r.at("random_value").get<double>(), truth.random_value);
    const bool optimal = std::find(truth.optimal.begin(), truth.optimal.end(), action) != truth.optimal.end();
    if (optimal) {
      EXPECT_EQ(r.at("regret").get<double>(), 0.0) << r.dump();
    } else {
      EXPECT_NEAR(r.at("regret").get<double>(), (truth.value - truth.q[k]) / range, 1e-12);
      EXPECT_GT(r.at("regret").get<double>(), 0.0);
    }
    EXPECT_FALSE(r.contains("score")) << "mode decisions has no episode to score";
  }
  // The check covered both cases: the 3-sample UCT chooses more than one stake.
  EXPECT_GE(chosen["UCT b=3"].size(), 2u);
  // The same records at one thread (the seeding contract; wall times aside).
  std::multiset<std::string> two, one;
  for (json r : records) r.erase("decision_seconds"), r["decision"].erase("seconds"), two.insert(r.dump());
  for (json r : run(input, "gambler-1", 1)) r.erase("decision_seconds"), r["decision"].erase("seconds"), one.insert(r.dump());
  EXPECT_EQ(one, two);
}

TEST_F(TruthStudy, EpisodeScoreIsTheDiscountedReturnOfTheTraceNormalised) {
  const json input = {{"env", "gambler"},
                      {"env_config", kGambler},
                      {"trials", 4},
                      {"steps", 12},
                      {"master_seed", 9},
                      {"planners", {{{"label", "UCT"}, {"planner", "uct"}, {"params", {{"budget", 200}, {"horizon", 10}}}}}}};
  const std::vector<json> records = run(input, "episodes", 2, true);
  ASSERT_EQ(records.size(), 4u);
  for (const json& r : records) {
    std::ifstream file(root_ / "episodes" / "episodes" / ("trial-" + std::to_string(r.at("trial").get<int>()) + "_UCT.json"));
    const json trace = json::parse(file);
    double j = 0.0, discount = 1.0;
    for (const json& reward : trace.at("rewards")) j += discount * reward.get<double>(), discount *= 0.95;  // default gamma
    EXPECT_NEAR(r.at("discounted_return").get<double>(), j, 1e-12);
    const double v = r.at("v_star").get<double>(), random = r.at("random_value").get<double>();
    EXPECT_NEAR(r.at("score").get<double>(), (j - random) / (v - random), 1e-12);
    EXPECT_TRUE(r.contains("regret"));
  }
}

TEST_F(TruthStudy, AnOptimalPlannerOnATrivialModelScoresOne) {
  // FrozenLake "SG", not slippery: "right" (2) enters the goal, reward 1; the other three
  // moves stay on S. V* = 1, Q*(stay) = γ·1, so a first "stay" would have regret
  // (1 - γ)/(1/(1 - γ)) = 0.0025 and the episode J = γ^k < 1 for k stays: both checks can fail.
  const json lake = {{"map", {"SG"}}, {"slippery", false}};
  const json input = {{"env", "frozenlake"},
                      {"env_config", lake},
                      {"trials", 3},
                      {"master_seed", 2},
                      {"planners",
                       {{{"label", "UCT"}, {"planner", "uct"}, {"params", {{"budget", 2000}, {"horizon", 5}}}},
                        {{"label", "AAGS"}, {"planner", "aags"}, {"params", {{"budget", 2000}, {"horizon", 5}, {"alpha", 0}}}}}}};
  for (const json& r : run(input, "lake")) {
    EXPECT_NEAR(r.at("v_star").get<double>(), 1.0, 1e-9);
    EXPECT_EQ(r.at("regret").get<double>(), 0.0) << r.at("label");
    EXPECT_NEAR(r.at("score").get<double>(), 1.0, 1e-9) << r.at("label");
  }
}

TEST(TruthScore, TheUniformRandomPolicyScoresZeroOnAverage) {
  // The zero of the score is the random policy's value from aags::solve: the mean score of
  // 20 000 uniformly random episodes of the slippery FrozenLake 4x4 (sampled by step(), 200
  // steps: γ^200 < 4e-5) is 0 within its 4-standard-error band; a random value off by a
  // few percent of V* - J_random would not be.
  const aags::FiniteMdp lake = textbook("frozenlake", json::object());
  const aags::Solution truth = aags::solve(lake, lake.initial_state(), {});
  aags::Rng rng(11);
  const int n = 20000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    aags::FiniteState s = lake.initial_state();
    double j = 0.0, discount = 1.0;
    for (int t = 0; t < 200; ++t) {
      const auto actions = lake.actions(s);
      const auto step = lake.step(s, actions[rng.integer(actions.size())], rng);
      j += discount * step.reward;
      discount *= 0.95;
      if (step.terminal) break;
      s = step.next;
    }
    const double score =
        aags::experiment::truth_fields(truth, lake.reward_bounds(), 0.95, truth.actions[0], j).at("score").get<double>();
    sum += score, sum2 += score * score;
  }
  const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
  EXPECT_LT(std::abs(mean), 4 * se) << "mean " << mean << " se " << se;
  EXPECT_LT(se, 0.05);  // the test has the power to see a shift of 0.2
}

TEST_F(TruthStudy, SailingRecordsGainNoField) {
  const json input = json::parse(R"({"env": "sailing", "env_config": {"size": 8}, "trials": 1, "steps": 2,
      "master_seed": 1, "planners": [{"planner": "uct", "params": {"budget": 20, "horizon": 5}}]})");
  const json r = run(input, "sailing").at(0);
  for (const char* key : {"regret", "score", "v_star", "q_star", "random_value", "discounted_return"}) {
    EXPECT_FALSE(r.contains(key)) << key;
  }
}

}  // namespace
