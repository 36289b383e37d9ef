// Planning quality against the exact solution (aags/experiment/truth.hpp): the regret and
// score of a record on a hand-made model whose Q* is computed by hand below, the solution
// cache under concurrent askers, and the report's score / regret columns (report.hpp) on
// hand-made records, paired by budget.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/experiment/report.hpp"
#include "aags/experiment/study.hpp"
#include "aags/experiment/truth.hpp"
#include "aags/solve.hpp"

namespace {

namespace fs = std::filesystem;
using aags::Action;
using aags::Outcome;
using nlohmann::json;
using testing::HasSubstr;

// State 0 has three actions; state 1 is an absorbing zero (one action, reward 0, stays).
//   a0: reward 1, terminal                                  Q* = 1
//   a1: reward 0.5, terminal                                Q* = 0.5
//   a2: 1/2 reward 1 terminal, 1/2 reward 0 to state 1      Q* = 0.5 + 0.5·γ·V(1) = 0.5
// V*(0) = 1; bounds [0, 1], so V_max - V_min = 1/(1-γ) = 10 at γ = 0.9 and the regret of
// a1 and a2 is (1 - 0.5)/10 = 0.05. The random policy: V(1) = 0, V(0) = (1 + 0.5 + 0.5)/3 = 2/3.
struct HandModel {
  using State = int;
  std::vector<Action> actions(const State& s) const { return s == 0 ? std::vector<Action>{0, 1, 2} : std::vector<Action>{0}; }
  aags::Transition<State> step(const State& s, Action a, aags::Rng& rng) const {
    const auto outcomes = transitions(s, a);
    double u = rng.uniform();
    for (const auto& o : outcomes) {
      if ((u -= o.probability) < 0) return {o.next, o.reward, o.terminal};
    }
    return {outcomes.back().next, outcomes.back().reward, outcomes.back().terminal};
  }
  aags::RewardBounds reward_bounds() const { return {0.0, 1.0}; }
  std::vector<Outcome<int>> transitions(const State& s, Action a) const {
    if (s == 1) return {{1.0, 1, 0.0, false}};
    if (a == 0) return {{1.0, 0, 1.0, true}};
    if (a == 1) return {{1.0, 0, 0.5, true}};
    return {{0.5, 0, 1.0, true}, {0.5, 1, 0.0, false}};
  }
};
static_assert(aags::ExplicitModel<HandModel>);

aags::Solution hand_solution(double gamma = 0.9) {
  aags::SolveOptions options;
  options.gamma = gamma;
  return aags::solve(HandModel{}, 0, options);
}

TEST(TruthFields, RegretIsZeroForTheOptimalActionAndTheNormalisedGapOtherwise) {
  const aags::Solution solution = hand_solution();
  const aags::RewardBounds bounds = HandModel{}.reward_bounds();
  const json best = aags::experiment::truth_fields(solution, bounds, 0.9, 0, std::nullopt);
  EXPECT_EQ(best.at("regret").get<double>(), 0.0);
  EXPECT_NEAR(best.at("v_star").get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(best.at("q_star").get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(best.at("random_value").get<double>(), 2.0 / 3.0, 1e-9);
  EXPECT_FALSE(best.contains("score"));  // mode "decisions": no episode, no score
  EXPECT_FALSE(best.contains("discounted_return"));
  for (Action a : {1, 2}) {
    const json f = aags::experiment::truth_fields(solution, bounds, 0.9, a, std::nullopt);
    EXPECT_NEAR(f.at("regret").get<double>(), 0.05, 1e-9) << "action " << a;
    EXPECT_NEAR(f.at("q_star").get<double>(), 0.5, 1e-9);
  }
  // The normalisation follows the truth's γ: at γ = 0.5 the range is 2, the regret 0.25.
  const json half = aags::experiment::truth_fields(hand_solution(0.5), bounds, 0.5, 1, std::nullopt);
  EXPECT_NEAR(half.at("regret").get<double>(), 0.25, 1e-9);
  // An action the start state does not have is refused, not scored.
  EXPECT_THROW(aags::experiment::truth_fields(solution, bounds, 0.9, 7, std::nullopt), aags::InvalidArgument);
}

TEST(TruthFields, ScoreIsOneAtTheOptimumZeroAtTheRandomValueAndLinearBetween) {
  const aags::Solution solution = hand_solution();
  const aags::RewardBounds bounds = HandModel{}.reward_bounds();
  const auto score = [&](double j) {
    return aags::experiment::truth_fields(solution, bounds, 0.9, 0, j).at("score").get<double>();
  };
  EXPECT_NEAR(score(1.0), 1.0, 1e-9);        // J = V*
  EXPECT_NEAR(score(2.0 / 3.0), 0.0, 1e-9);  // J = J_random
  EXPECT_NEAR(score(0.0), -2.0, 1e-9);       // (0 - 2/3)/(1/3): worse than random is negative
  EXPECT_NEAR(score(0.5), -0.5, 1e-9);
  const json f = aags::experiment::truth_fields(solution, bounds, 0.9, 0, 0.5);
  EXPECT_EQ(f.at("discounted_return").get<double>(), 0.5);
  // A model where every policy is optimal (the random one too): the score is null.
  aags::Solution flat = solution;
  flat.random_value = flat.value;
  EXPECT_TRUE(aags::experiment::truth_fields(flat, bounds, 0.9, 0, 1.0).at("score").is_null());
}

TEST(SolutionCache, SolvesOncePerKeyWhateverTheNumberOfThreads) {
  std::atomic<int> solves{0};
  const std::string key = aags::experiment::truth_key("hand", json::object(), json::array({0}), 0.9);
  std::vector<std::thread> threads;
  std::vector<double> values(8, 0.0);
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      values[t] = aags::experiment::cached_solution(key, [&] {
                    ++solves;
                    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // others arrive meanwhile
                    return hand_solution();
                  })->value;
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(solves.load(), 1);
  for (double v : values) EXPECT_NEAR(v, 1.0, 1e-9);
  // Another γ is another key; a failing solve is rethrown and not kept.
  const std::string other = aags::experiment::truth_key("hand", json::object(), json::array({0}), 0.5);
  EXPECT_NE(other, key);
  EXPECT_THROW(aags::experiment::cached_solution(other, []() -> aags::Solution { throw aags::InvalidArgument("boom"); }),
               aags::InvalidArgument);
  EXPECT_NEAR(aags::experiment::cached_solution(other, [] { return hand_solution(0.5); })->value, 1.0, 1e-9);
  // Key order in a config does not matter (the JSON dump sorts keys).
  EXPECT_EQ(aags::experiment::truth_key("e", json::parse(R"({"a": 1, "b": 2})"), 0, 0.9),
            aags::experiment::truth_key("e", json::parse(R"({"b": 2, "a": 1})"), 0, 0.9));
}

TEST(StudyGamma, DefaultsToPointNineFiveAndIsCheckedAndKeptOnlyWhenGiven) {
  json config = {{"env", "grid_world"},
                 {"trials", 1},
                 {"master_seed", 1},
                 {"planners", json::array({{{"planner", "uct"}, {"params", {{"budget", 10}}}}})}};
  const auto plain = aags::experiment::StudyConfig::from_json(config);
  EXPECT_EQ(plain.gamma, 0.95);
  EXPECT_FALSE(plain.to_json().contains("gamma"));  // old config.json files stay equal
  config["gamma"] = 0.5;
  const auto half = aags::experiment::StudyConfig::from_json(config);
  EXPECT_EQ(half.gamma, 0.5);
  EXPECT_EQ(half.to_json().at("gamma"), 0.5);
  EXPECT_EQ(aags::experiment::StudyConfig::from_json(half.to_json()).to_json(), half.to_json());
  for (const json& bad : {json(0), json(1), json(-0.5), json(1.5), json("0.9"), json(nullptr)}) {
    config["gamma"] = bad;
    try {
      (void)aags::experiment::StudyConfig::from_json(config);
      ADD_FAILURE() << "accepted gamma = " << bad.dump();
    } catch (const aags::InvalidArgument& error) {
      EXPECT_THAT(error.what(), HasSubstr("gamma = " + bad.dump()));
      EXPECT_THAT(error.what(), HasSubstr("(0, 1)"));
    }
  }
}

// Records of two entries at two budgets: score and regret as the runner writes them.
json truth_record(const std::string& label, int budget, int trial, json score, double regret) {
  return {{"label", label},
          {"planner", label.rfind("UCT", 0) == 0 ? "uct" : "aags"},
          {"params", {{"budget", budget}}},
          {"trial", trial},
          {"total_reward", 0.0},
          {"reef_steps", 0},
          {"decision_seconds", {{"median", 0.001}, {"mean", 0.001}, {"max", 0.001}}},
          {"samples", {{"per_decision_mean", budget}, {"total", budget}, {"per_decision_max", budget}}},
          {"score", score},
          {"regret", regret}};
}

json truth_config() {
  json planners = json::array();
  for (const char* name : {"UCT", "AAGS"}) {
    for (int budget : {100, 1000}) {
      planners.push_back({{"label", std::string(name) + " budget=" + std::to_string(budget)},
                          {"planner", std::string(name) == "UCT" ? "uct" : "aags"},
                          {"params", {{"budget", budget}}}});
    }
  }
  return {{"env", "gambler"}, {"trials", 3}, {"master_seed", 1}, {"planners", planners}};
}

// Scores (trial 0, 1, 2): UCT 100: 0.2, 0.4, 0.6; UCT 1000: 0.5, 0.7, 0.9;
// AAGS 100: 0.1, null, 0.3 (trial 1's problem has no score); AAGS 1000: 1, 1, 1.
// Regrets: UCT 0.1 each; AAGS 100: 0, 0.3, 0; AAGS 1000: 0 each.
// By hand: AAGS 100 score mean 0.2 over 2 trials, minus UCT 100 over trials 0, 2:
// (0.1-0.2, 0.3-0.6) -> -0.2; AAGS 1000 score - UCT 1000: (0.5, 0.3, 0.1) -> 0.3;
// AAGS 100 regret mean 0.1, minus UCT 100: (-0.1, 0.2, -0.1) -> 0.
std::vector<json> truth_records() {
  std::vector<json> r;
  const double uct100[3] = {0.2, 0.4, 0.6}, uct1000[3] = {0.5, 0.7, 0.9};
  const json aags100[3] = {0.1, nullptr, 0.3};
  const double aags100_regret[3] = {0.0, 0.3, 0.0};
  for (int t = 0; t < 3; ++t) {
    r.push_back(truth_record("UCT budget=100", 100, t, uct100[t], 0.1));
    r.push_back(truth_record("UCT budget=1000", 1000, t, uct1000[t], 0.1));
    r.push_back(truth_record("AAGS budget=100", 100, t, aags100[t], aags100_regret[t]));
    r.push_back(truth_record("AAGS budget=1000", 1000, t, 1.0, 0.0));
  }
  return r;
}

TEST(TruthReport, ScoreAndRegretMeansAndPairedDifferencesByBudget) {
  aags::experiment::ReportOptions options;
  options.baseline = "UCT";
  options.pair_by = "budget";
  const auto report = aags::experiment::summarize(truth_config(), truth_records(), options);
  ASSERT_TRUE(report.has_score && report.has_regret);
  ASSERT_EQ(report.entries.size(), 4u);
  const auto& uct100 = report.entries[0];
  const auto& aags100 = report.entries[2];
  const auto& aags1000 = report.entries[3];
  EXPECT_NEAR(uct100.score->mean, 0.4, 1e-12);
  EXPECT_NEAR(report.entries[1].score->mean, 0.7, 1e-12);
  EXPECT_EQ(*aags100.baseline, "UCT budget=100");
  EXPECT_EQ(*aags1000.baseline, "UCT budget=1000");
  EXPECT_NEAR(aags100.score->mean, 0.2, 1e-12);
  EXPECT_NEAR(aags100.score_difference->mean, -0.2, 1e-12);
  EXPECT_NEAR(aags1000.score_difference->mean, 0.3, 1e-12);
  EXPECT_GE(aags1000.score_difference->low, 0.1 - 1e-12);  // bootstrap means stay within the data
  EXPECT_LE(aags1000.score_difference->high, 0.5 + 1e-12);
  EXPECT_EQ(aags1000.score->low, 1.0);  // constant data
  EXPECT_NEAR(aags100.regret->mean, 0.1, 1e-12);
  EXPECT_NEAR(aags100.regret_difference->mean, 0.0, 1e-12);
  EXPECT_NEAR(uct100.regret->mean, 0.1, 1e-12);

  // Records without the fields (sailing, or written before them): no score columns.
  std::vector<json> old = truth_records();
  for (json& r : old) r.erase("score"), r.erase("regret");
  const auto plain = aags::experiment::summarize(truth_config(), old, options);
  EXPECT_FALSE(plain.has_score || plain.has_regret);
  EXPECT_FALSE(plain.entries[2].score);
  EXPECT_THAT(aags::experiment::format_table(plain), testing::Not(HasSubstr("score")));
  EXPECT_THAT(aags::experiment::format_csv(plain), testing::Not(HasSubstr("score")));
}

std::string read_text(const fs::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

TEST(TruthReport, TheCommandShowsTheScoreColumns) {
  const fs::path dir = fs::temp_directory_path() / ("aags_truth_report_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "config.json") << truth_config().dump(2);
  {
    std::ofstream lines(dir / "trials.jsonl");
    for (const json& r : truth_records()) lines << r.dump() << '\n';
  }
  const std::string base = std::string(AAGS_CLI_PATH) + " report " + dir.string() + " --baseline UCT --pair-by budget";
  ASSERT_EQ(std::system((base + " --csv > " + (dir / "out.txt").string()).c_str()), 0);
  std::istringstream table(read_text(dir / "out.txt"));
  std::string header, row;
  std::getline(table, header);
  EXPECT_THAT(header, HasSubstr("score [95% CI]"));
  EXPECT_THAT(header, HasSubstr("score - UCT (same budget)"));
  EXPECT_THAT(header, HasSubstr("regret [95% CI]"));
  for (int i = 0; i < 4; ++i) std::getline(table, row);  // AAGS budget=1000
  EXPECT_THAT(row, HasSubstr("1.000 [1.000, 1.000]"));
  EXPECT_THAT(row, HasSubstr("0.300 ["));
  EXPECT_THAT(row, HasSubstr("  0 [0, 0]"));  // its regret, in %.3g (regrets are often ~1e-4)
  std::istringstream csv(read_text(dir / "summary.csv"));
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr(",score_mean,score_low,score_high,score_diff_mean"));
  EXPECT_THAT(header, testing::EndsWith(",regret_diff_high"));
  ASSERT_EQ(std::system((base + " --json > " + (dir / "out.json").string()).c_str()), 0);
  const json summary = json::parse(read_text(dir / "out.json"));
  EXPECT_NEAR(summary.at("entries")[2].at("score").at("mean").get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(summary.at("entries")[3].at("score_difference").at("mean").get<double>(), 0.3, 1e-12);
  EXPECT_NEAR(summary.at("entries")[2].at("regret").at("mean").get<double>(), 0.1, 1e-12);
  fs::remove_all(dir);
}

}  // namespace
