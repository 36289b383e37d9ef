// A finite MDP given by its transition table (aags/env/finite_mdp.hpp).
#include "aags/env/finite_mdp.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "aags/env/describe.hpp"
#include "aags/error.hpp"

namespace aags {
namespace {

std::string where(const FiniteMdpSpec& spec, std::size_t s, std::size_t a) {
  return spec.name + " table[" + std::to_string(s) + "][" + std::to_string(a) + "]";
}

// Checks one (s, a)'s outcomes and merges those with the same (next, reward, terminal), in
// the order of their first appearance (so that step() and transitions() list them alike).
std::vector<FiniteOutcome> checked_and_merged(const FiniteMdpSpec& spec, std::size_t s, std::size_t a) {
  const std::vector<FiniteOutcome>& outcomes = spec.table[s][a];
  const int num_states = static_cast<int>(spec.table.size());
  if (outcomes.empty()) throw_invalid(where(spec, s, a), "no outcomes", "expected at least one outcome");
  double total = 0.0;
  std::vector<FiniteOutcome> merged;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const FiniteOutcome& o = outcomes[i];
    const std::string at = where(spec, s, a) + "[" + std::to_string(i) + "]";
    if (!(o.probability >= 0.0 && o.probability <= 1.0)) throw_invalid(at + ".probability", o.probability, "expected a probability in [0, 1]");
    if (o.next < 0 || o.next >= num_states) {
      throw_invalid(at + ".next", o.next, "expected a state in 0.." + std::to_string(num_states - 1));
    }
    if (!(o.reward >= spec.bounds.min && o.reward <= spec.bounds.max)) {
      throw_invalid(at + ".reward", o.reward,
                    "expected a reward within the declared bounds [" + std::to_string(spec.bounds.min) + ", " +
                        std::to_string(spec.bounds.max) + "]");
    }
    total += o.probability;
    if (o.probability == 0.0) continue;  // never sampled: not an outcome
    const auto same = std::find_if(merged.begin(), merged.end(), [&](const FiniteOutcome& m) {
      return m.next == o.next && m.reward == o.reward && m.terminal == o.terminal;
    });
    if (same != merged.end()) {
      same->probability += o.probability;
    } else {
      merged.push_back(o);
    }
  }
  if (std::abs(total - 1.0) > 1e-9) throw_invalid(where(spec, s, a) + " probabilities", total, "expected a sum of 1 (within 1e-9)");
  return merged;
}

}  // namespace

FiniteMdp::FiniteMdp(FiniteMdpSpec spec) {
  if (spec.table.empty()) throw_invalid(spec.name + " table", "no states", "expected at least one state");
  if (!(spec.bounds.min <= spec.bounds.max)) {
    throw_invalid(spec.name + " reward bounds", std::to_string(spec.bounds.min) + " > " + std::to_string(spec.bounds.max),
                  "expected min <= max");
  }
  const int num_states = static_cast<int>(spec.table.size());
  if (spec.start < 0 || spec.start >= num_states) {
    throw_invalid(spec.name + " start", spec.start, "expected a state in 0.." + std::to_string(num_states - 1));
  }
  if (spec.goal && (*spec.goal < 0 || *spec.goal >= num_states)) {
    throw_invalid(spec.name + " goal", *spec.goal, "expected a state in 0.." + std::to_string(num_states - 1));
  }
  if (spec.time_limit < 1) throw_invalid(spec.name + " time_limit", spec.time_limit, "expected >= 1");
  if (spec.width < 0) throw_invalid(spec.name + " width", spec.width, "expected >= 0");
  actions_.resize(spec.table.size());
  for (std::size_t s = 0; s < spec.table.size(); ++s) {
    if (spec.table[s].empty()) throw_invalid(spec.name + " table[" + std::to_string(s) + "]", "no actions", "expected at least one action");
    for (std::size_t a = 0; a < spec.table[s].size(); ++a) {
      spec.table[s][a] = checked_and_merged(spec, s, a);
      actions_[s].push_back(static_cast<Action>(a));
    }
  }
  // The states an episode can be in: the start and every state a non-terminal transition
  // enters from one of them (a graph search; the order does not matter for the count).
  std::vector<std::uint8_t> seen(spec.table.size(), 0);
  std::vector<int> frontier{spec.start};
  seen[static_cast<std::size_t>(spec.start)] = 1;
  while (!frontier.empty()) {
    const int state = frontier.back();
    frontier.pop_back();
    ++state_count_;
    for (const auto& outcomes : spec.table[static_cast<std::size_t>(state)]) {
      for (const FiniteOutcome& o : outcomes) {
        if (o.terminal || seen[static_cast<std::size_t>(o.next)] != 0) continue;
        seen[static_cast<std::size_t>(o.next)] = 1;
        frontier.push_back(o.next);
      }
    }
  }
  spec_ = std::make_shared<const FiniteMdpSpec>(std::move(spec));
}

std::span<const Action> FiniteMdp::actions(const State& state) const noexcept {
  assert(state.index >= 0 && state.index < num_states());
  return actions_[static_cast<std::size_t>(state.index)];
}

std::span<const FiniteOutcome> FiniteMdp::outcomes(int state, Action action) const noexcept {
  assert(state >= 0 && state < num_states());
  const auto& row = spec_->table[static_cast<std::size_t>(state)];
  assert(action >= 0 && static_cast<std::size_t>(action) < row.size());
  return row[static_cast<std::size_t>(action)];
}

// Inverse-CDF sampling of the listed outcomes with one uniform: outcome i is drawn exactly
// with its probability (up to the 2^-53 grid of the uniform); rounding of the running sum
// falls to the last outcome.
Transition<FiniteState> FiniteMdp::step(const State& state, Action action, Rng& rng) const noexcept {
  const std::span<const FiniteOutcome> list = outcomes(state.index, action);
  const FiniteOutcome* chosen = &list.back();
  if (list.size() > 1) {
    const double u = rng.uniform();
    double cumulative = 0.0;
    for (const FiniteOutcome& o : list) {
      cumulative += o.probability;
      if (u < cumulative) {
        chosen = &o;
        break;
      }
    }
  }
  return {{chosen->next}, chosen->reward, chosen->terminal};
}

std::vector<Outcome<FiniteState>> FiniteMdp::transitions(const State& state, Action action) const {
  if (state.index < 0 || state.index >= num_states()) {
    throw_invalid(name() + " state", state.index, "expected a state in 0.." + std::to_string(num_states() - 1));
  }
  const auto& row = spec_->table[static_cast<std::size_t>(state.index)];
  if (action < 0 || static_cast<std::size_t>(action) >= row.size()) {
    throw_invalid(name() + " action", action,
                  "expected an action of state " + std::to_string(state.index) + " in 0.." + std::to_string(row.size() - 1));
  }
  std::vector<Outcome<FiniteState>> out;
  out.reserve(row[static_cast<std::size_t>(action)].size());
  for (const FiniteOutcome& o : row[static_cast<std::size_t>(action)]) out.push_back({o.probability, {o.next}, o.reward, o.terminal});
  return out;
}

nlohmann::json FiniteMdp::state_json(const State& state) const {
  const Cell p = position(state);
  return {{"state", state.index}, {"x", p.x}, {"y", p.y}};
}

nlohmann::json FiniteMdp::trace_header() const {
  return {{"env", spec_->name}, {"states", num_states()}, {"width", spec_->width}};
}

static_assert(Environment<FiniteMdp>);
static_assert(ExplicitModel<FiniteMdp>);
static_assert(HasStateJson<FiniteMdp>);
static_assert(HasPoseJson<FiniteMdp>);
static_assert(HasTraceHeader<FiniteMdp>);

}  // namespace aags
