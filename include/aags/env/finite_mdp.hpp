#pragma once
// A finite MDP given by its transition table: the home of the textbook environments of the
// truth suite (docs/ENVIRONMENTS.md, "Textbook environments"; docs/ALGORITHMS.md §10).
// Every one of them (frozenlake, gambler, riverswim, sixarms, cliff, corridor) is built as a
// FiniteMdp by its builder in aags/env/textbook.hpp, so that one type serves them all: the
// planners are instantiated once for the lot, step() samples exactly the table that
// transitions() lists, and aags::solve (aags/solve.hpp) solves them exactly.
//
// States are indices 0..S-1. Every state has the same actions 0..A(s)-1 listed in the table
// (a state only ever entered through a terminal transition still lists its actions, so a
// planner asked to plan there does not fail). Outcomes of one (s, a) with the same
// (next, reward, terminal) are merged when the table is built, so that each appears once.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/env/episode.hpp"
#include "aags/model.hpp"
#include "aags/rng.hpp"

namespace aags {

struct FiniteState {
  int index = 0;
  friend bool operator==(const FiniteState&, const FiniteState&) = default;
};

struct FiniteOutcome {
  double probability = 0.0;
  int next = 0;
  double reward = 0.0;
  bool terminal = false;
};

// What a builder hands to FiniteMdp.
struct FiniteMdpSpec {
  std::string name;                                             // "frozenlake", … (messages, records)
  std::vector<std::vector<std::vector<FiniteOutcome>>> table;   // table[s][a] = outcomes of a in s
  int start = 0;
  RewardBounds bounds;          // declared reward bounds (every reward of the table lies inside)
  int time_limit = 100;         // steps of an episode
  int width = 0;                // grid layout of position(): x = s % width, y = s / width (0: x = s, y = 0)
  std::optional<int> goal;      // the goal state of the episode metrics (none: goal() is (-1, -1))
  std::vector<std::string> action_names;  // one per action index, for traces and docs
  nlohmann::json config = nlohmann::json::object();  // the resolved config, make_env's keys (to_json())
};

class FiniteMdp {
 public:
  using State = FiniteState;

  // Checks the table (InvalidArgument naming the state and action): every state has at
  // least one action, every (s, a) at least one outcome, probabilities in [0, 1] summing to 1
  // within 1e-9, next in 0..S-1, rewards within the declared bounds, start in range; then
  // merges duplicate outcomes.
  explicit FiniteMdp(FiniteMdpSpec spec);

  // GenerativeModel (aags/model.hpp).
  std::span<const Action> actions(const State& state) const noexcept;
  Transition<State> step(const State& state, Action action, Rng& rng) const noexcept;
  RewardBounds reward_bounds() const noexcept { return spec_->bounds; }

  // ExplicitModel (aags/model.hpp) and the table itself.
  std::vector<Outcome<State>> transitions(const State& state, Action action) const;
  std::span<const FiniteOutcome> outcomes(int state, Action action) const noexcept;
  int num_states() const noexcept { return static_cast<int>(spec_->table.size()); }
  // The states an episode from the start can be in (aags/model.hpp, state_count): the start
  // and the states non-terminal transitions enter from there.
  std::size_t state_count() const noexcept { return state_count_; }

  // Environment (aags/env/episode.hpp).
  State initial_state() const noexcept { return {spec_->start}; }
  int time_limit() const noexcept { return spec_->time_limit; }
  Cell goal() const noexcept { return spec_->goal ? cell(*spec_->goal) : Cell{-1, -1}; }
  Cell position(const State& state) const noexcept { return cell(state.index); }
  bool on_reef(const State&) const noexcept { return false; }

  const std::string& name() const noexcept { return spec_->name; }
  const std::vector<std::string>& action_names() const noexcept { return spec_->action_names; }
  nlohmann::json to_json() const { return spec_->config; }
  // Traces (aags/env/describe.hpp): a state is {"state": s, "x", "y"}; the world is
  // {"env", "states", "width"}.
  nlohmann::json state_json(const State& state) const;
  nlohmann::json pose_json(const State& state) const { return {state.index}; }
  nlohmann::json trace_header() const;

 private:
  Cell cell(int s) const noexcept {
    return spec_->width > 0 ? Cell{s % spec_->width, s / spec_->width} : Cell{s, 0};
  }

  // Shared, immutable: copies of the model (one per planner, per thread) are cheap.
  std::shared_ptr<const FiniteMdpSpec> spec_;
  std::vector<std::vector<Action>> actions_;  // actions_[s] = 0..A(s)-1
  std::size_t state_count_ = 0;
};

}  // namespace aags

template <>
struct std::hash<aags::FiniteState> {
  std::size_t operator()(const aags::FiniteState& s) const noexcept {
    std::uint64_t word = static_cast<std::uint32_t>(s.index);
    return static_cast<std::size_t>(aags::splitmix64(word));
  }
};
