// The episode runner (include/aags/experiment/episode_runner.hpp), the one episode loop:
// the loop against a hand-written one on the same streams, the by-name entry point on a
// problem whose optimal episode is known, the decision statistics by hand, and the traces
// built from the environments' optional describe members (aags/env/describe.hpp) or their
// defaults for an environment without them (the user example CliffWalk).
#include "aags/experiment/episode_runner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../examples/custom_env/cliff_walk.hpp"
#include "aags/env/factory.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/uct.hpp"

namespace aags::experiment {
namespace {

using nlohmann::json;

static_assert(!HasPoseJson<example::CliffWalk> && !HasStateJson<example::CliffWalk> &&
              !HasTraceHeader<example::CliffWalk>);

// The loop of the header comment, written out with the same planner seed and dynamics
// stream: run_episode must take the same actions and give the same metrics.
TEST(EpisodeRunner, AgreesWithAHandWrittenLoop) {
  const example::CliffWalk env{.length = 8, .slip = 0.3};
  UctConfig config;
  config.budget = 100;
  config.horizon = 10;
  config.seed = 4;

  UctPlanner<example::CliffWalk> by_hand_planner(env, config);
  Rng by_hand_rng(11);
  std::vector<Action> by_hand_actions;
  auto state = env.initial_state();
  EpisodeTracker<example::CliffWalk> tracker(env, state);
  for (int t = 0; t < env.time_limit(); ++t) {
    const Action a = by_hand_planner.plan(state).action;
    by_hand_actions.push_back(a);
    const auto transition = env.step(state, a, by_hand_rng);
    tracker.record(transition);
    if (transition.terminal) break;
    state = transition.next;
  }

  UctPlanner<example::CliffWalk> planner(env, config);
  Rng rng(11);
  std::vector<Action> actions;
  const EpisodeResult result =
      run_episode(env, planner, rng, {}, [&](const Decision& d, const auto&) { actions.push_back(d.action); });
  EXPECT_EQ(actions, by_hand_actions);
  EXPECT_EQ(to_json(result.metrics), to_json(tracker.metrics()));
  EXPECT_EQ(result.decision_seconds.size(), by_hand_actions.size());
  EXPECT_EQ(result.decision_samples.size(), by_hand_actions.size());
  EXPECT_TRUE(result.trace.is_null());  // not asked for
}

TEST(EpisodeRunner, StepsCapTheEpisode) {
  const example::CliffWalk env{.length = 40, .slip = 0.0};
  AagsConfig config;
  config.budget = 30;
  config.horizon = 5;
  AagsPlanner<example::CliffWalk> planner(env, config);
  Rng rng(1);
  EXPECT_EQ(run_episode(env, planner, rng, {.steps = 3}).metrics.steps, 3);
  EXPECT_EQ(run_episode(env, planner, rng, {.steps = 0}).metrics.steps, 0);
}

// Without describe members: poses [x, y] and states {"x", "y"} from position(), no world keys.
TEST(EpisodeRunner, DefaultTraceOfAnEnvironmentWithoutDescribeMembers) {
  const example::CliffWalk env{.length = 5, .slip = 0.0};
  UctConfig config;
  config.budget = 200;
  config.horizon = 6;
  UctPlanner<example::CliffWalk> planner(env, config);
  Rng rng(2);
  const EpisodeResult result = run_episode(env, planner, rng, {.record_trace = true});
  EXPECT_EQ(result.start, json({1, 0}));
  EXPECT_EQ(result.goal, json({4, 0}));
  const json& trace = result.trace;
  EXPECT_EQ(trace.size(), 4u) << trace.dump();  // goal, states, actions, rewards
  EXPECT_EQ(trace.at("goal"), json({4, 0}));
  ASSERT_EQ(trace.at("states").size(), trace.at("actions").size() + 1);
  EXPECT_EQ(trace.at("states")[0], json({{"x", 1}, {"y", 0}}));
  EXPECT_EQ(trace.at("actions").size(), static_cast<std::size_t>(result.metrics.steps));
  double total = 0.0;
  for (const json& r : trace.at("rewards")) total += r.get<double>();
  EXPECT_DOUBLE_EQ(total, result.metrics.total_reward);
}

TEST(EpisodeRunner, SailingTraceHasPosesWindAndTheGrid) {
  const AnyEnvironment env = make_env("sailing", {{"size", 12}, {"seed", 3}});
  const Sailing& sailing = std::get<Sailing>(env);
  const EpisodeResult result = run_episode_by_name(env, "uct", {{"budget", 50}, {"seed", 1}}, 9, {.steps = 4, .record_trace = true});
  const SailingState& s0 = sailing.initial_state();
  EXPECT_EQ(result.start, json({s0.x(), s0.y(), s0.heading()}));
  const json& trace = result.trace;
  EXPECT_EQ(trace.at("width"), 12);
  EXPECT_EQ(trace.at("height"), 12);
  ASSERT_EQ(trace.at("states").size(), 5u);
  const json& first = trace.at("states")[0];
  EXPECT_EQ(first.at("x"), s0.x());
  EXPECT_EQ(first.at("heading"), s0.heading());
  const std::string wind = first.at("wind");
  ASSERT_EQ(wind.size(), 144u);
  for (int c = 0; c < 144; ++c) EXPECT_EQ(wind[static_cast<std::size_t>(c)] - '0', s0.wind(c)) << c;
  EXPECT_FALSE(trace.contains("trap"));
}

TEST(EpisodeRunner, TunnelTraceNamesTheTrap) {
  const AnyEnvironment env = make_env("grid_tunnel");
  const EpisodeResult result = run_episode_by_name(env, "gbop", {{"budget", 50}}, 1, {.steps = 2, .record_trace = true});
  EXPECT_EQ(result.trace.at("trap"), json({27, 5}));
  EXPECT_EQ(result.trace.at("width"), 35);
  EXPECT_EQ(result.trace.at("states")[0], json({{"x", 25}, {"y", 5}}));
  EXPECT_EQ(result.start, json({25, 5}));
}

TEST(EpisodeRunner, ByNameEpisodesReachTheGoal) {
  // Deterministic grid world, goal 4 cells away, rewarded only on arrival (terminal): each
  // planner gets there in exactly 4 steps and the metrics say so. UCT gets a larger budget:
  // at 1500 samples its random rollouts find the 4-step path for only 5 to 7 of 10 seeds
  // (measured with seeds 2..11), at 5000 for 15 of 15 (seeds 2..16).
  const AnyEnvironment env = make_env(
      "grid_world", {{"size", 9}, {"start", {1, 1}}, {"goal", {5, 1}}, {"slip_prob", 0.0}, {"goal_radius", 1.0}, {"time_limit", 30}});
  for (const char* planner : {"aags", "gbop", "uct"}) {
    const std::uint64_t budget = std::string(planner) == "uct" ? 5000 : 1500;
    json config = {{"gamma", 0.95}, {"budget", budget}, {"horizon", 10}, {"seed", 2}};
    if (std::string(planner) == "uct") config["c"] = 5.0, config["rollout"] = 5;
    if (std::string(planner) == "aags") config["alpha"] = 0.0;  // values the goal by its lower bound
    const EpisodeResult episode = run_episode_by_name(env, planner, config, 99);
    EXPECT_EQ(episode.metrics.first_step_at_goal, 4) << planner;
    EXPECT_TRUE(episode.metrics.terminal) << planner;
    EXPECT_EQ(episode.metrics.steps, 4) << planner;
    EXPECT_DOUBLE_EQ(episode.metrics.initial_distance, 4.0);
    const json statistics = decision_statistics_json(episode);
    EXPECT_EQ(statistics.at("decisions"), 4u);
    EXPECT_LE(statistics.at("samples").at("per_decision_max").get<std::uint64_t>(), budget);
    EXPECT_LE(statistics.at("decision_seconds").at("median").get<double>(),
              statistics.at("decision_seconds").at("max").get<double>());
  }
}

TEST(EpisodeRunner, DecisionStatisticsByHand) {
  EpisodeResult episode;
  episode.decision_seconds = {0.004, 0.001, 0.003, 0.002};
  episode.decision_samples = {10, 20, 30, 500};
  const json statistics = decision_statistics_json(episode);
  EXPECT_EQ(statistics.at("decisions"), 4u);
  EXPECT_DOUBLE_EQ(statistics.at("decision_seconds").at("mean").get<double>(), 0.0025);
  EXPECT_DOUBLE_EQ(statistics.at("decision_seconds").at("median").get<double>(), 0.0025);
  EXPECT_DOUBLE_EQ(statistics.at("decision_seconds").at("max").get<double>(), 0.004);
  EXPECT_EQ(statistics.at("samples").at("total"), 560u);
  EXPECT_DOUBLE_EQ(statistics.at("samples").at("per_decision_mean").get<double>(), 140.0);
  EXPECT_EQ(statistics.at("samples").at("per_decision_max"), 500u);
  const json none = decision_statistics_json(EpisodeResult{});
  EXPECT_EQ(none.at("decisions"), 0u);
  EXPECT_EQ(none.at("samples").at("per_decision_mean"), 0.0);
  EXPECT_TRUE(none.at("diagnostics").at("h_margin").is_null());  // no decision: no mean
}

TEST(EpisodeRunner, DiagnosticsMeansByHand) {
  // Three decisions; NaN (a quantity the planner lacks) is left out of its mean:
  // max_depth (2 + 4 + 6)/3 = 4, vacuous (0.5 + 1)/2 = 0.75, known (0 + 3 + 6)/3 = 3,
  // h_margin (0.1 + 0.2 + 0.6)/3 = 0.3, chosen count (1 + 2 + 6)/3 = 3, frame all NaN: null,
  // interval width (0.25 + 0.75)/2 = 0.5.
  EpisodeResult episode;
  episode.decision_seconds = {0.0, 0.0, 0.0};
  episode.decision_samples = {1, 1, 1};
  const double nan = DecisionDiagnostics::kAbsent;
  episode.decision_diagnostics = {{2, 0.5, 0, 0.1, 1, nan, 0.25}, {4, nan, 3, 0.2, 2, nan, nan}, {6, 1.0, 6, 0.6, 6, nan, 0.75}};
  const json d = decision_statistics_json(episode).at("diagnostics");
  EXPECT_DOUBLE_EQ(d.at("max_depth").get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(d.at("vacuous_fraction").get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(d.at("known_edges").get<double>(), 3.0);
  EXPECT_NEAR(d.at("h_margin").get<double>(), 0.3, 1e-15);
  EXPECT_DOUBLE_EQ(d.at("chosen_root_count").get<double>(), 3.0);
  EXPECT_TRUE(d.at("chosen_frame_mass").is_null());
  EXPECT_DOUBLE_EQ(d.at("interval_width").get<double>(), 0.5);
  EXPECT_EQ(d.size(), 7u);
}

TEST(EpisodeRunner, DiagnosticsRowTakesTheChosenActionsEntries) {
  Decision decision;
  decision.action = 7;
  decision.actions = {{3, 0, 0, 0, 4}, {7, 0, 0, 0, 9}};
  decision.diagnostics.max_depth = 12;
  decision.diagnostics.known_edges = 5;
  decision.diagnostics.h_margin = 0.25;
  decision.diagnostics.frame_mass_root = {0.7, 0.4};
  const DiagnosticsRow row = diagnostics_row(decision);
  EXPECT_EQ(row.max_depth, 12.0);
  EXPECT_EQ(row.known_edges, 5.0);
  EXPECT_EQ(row.h_margin, 0.25);
  EXPECT_TRUE(std::isnan(row.vacuous_fraction));
  EXPECT_EQ(row.chosen_root_count, 9.0);  // action 7 is the second root action
  EXPECT_EQ(row.chosen_frame_mass, 0.4);
  decision.diagnostics.frame_mass_root.clear();  // GBOP, UCT
  EXPECT_TRUE(std::isnan(diagnostics_row(decision).chosen_frame_mass));
}

TEST(EpisodeRunner, EpisodeKeepsEveryDecisionsDiagnostics) {
  // A whole AAGS episode by name: one row per decision, the record's means are theirs.
  const AnyEnvironment env = make_env(
      "grid_world", {{"size", 7}, {"start", {1, 1}}, {"goal", {4, 1}}, {"slip_prob", 0.2}, {"time_limit", 6}});
  const EpisodeResult episode = run_episode_by_name(env, "aags", {{"budget", 100}, {"horizon", 8}, {"seed", 4}}, 5);
  ASSERT_EQ(episode.decision_diagnostics.size(), episode.decision_samples.size());
  ASSERT_FALSE(episode.decision_diagnostics.empty());
  double depth = 0.0;
  for (const DiagnosticsRow& row : episode.decision_diagnostics) {
    depth += row.max_depth;
    EXPECT_GE(row.max_depth, 1.0);
    EXPECT_LE(row.max_depth, 8.0);
    EXPECT_FALSE(std::isnan(row.chosen_frame_mass));  // AAGS has frame masses
  }
  const json d = decision_statistics_json(episode).at("diagnostics");
  EXPECT_DOUBLE_EQ(d.at("max_depth").get<double>(), depth / static_cast<double>(episode.decision_diagnostics.size()));
}

}  // namespace
}  // namespace aags::experiment
