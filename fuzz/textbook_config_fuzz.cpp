// libFuzzer harness: the textbook environments' config readers and builders
// (aags/env/textbook.hpp) fed arbitrary JSON.
//
// The input is the bytes of a JSON document, parsed the way the CLI does
// (aags::experiment::parse_json_text). The document goes to the table of every textbook
// environment (frozenlake, gambler, riverswim, sixarms, cliff, corridor). Each from_json
// must either throw aags::InvalidArgument (any other exception, a crash, a sanitizer report
// or a hang is a finding) or return a config that
//   * passes validate(), round-trips (from_json(to_json(c)) writes the same JSON) and writes
//     every key of its table;
//   * builds without an exception (a validated config is a buildable one), into a table
//     whose every (s, a) has outcomes with probabilities in (0, 1] summing to 1 within 1e-9,
//     successors in range, rewards inside the declared bounds, the start in range;
//   * rebuilds by name from its resolved config (make_textbook(name, env.to_json())) into the
//     same environment;
//   * samples, from the start state, only outcomes that transitions() lists.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#include "aags/env/textbook.hpp"
#include "aags/error.hpp"
#include "aags/experiment/files.hpp"
#include "fuzz_input.hpp"

namespace {

using aags::fuzz::require;
constexpr const char* kHarness = "textbook_config_fuzz";

void check_mdp(const aags::FiniteMdp& env) {
  const aags::RewardBounds bounds = env.reward_bounds();
  require(bounds.min <= bounds.max, kHarness, "reward bounds min <= max");
  require(env.initial_state().index >= 0 && env.initial_state().index < env.num_states(), kHarness, "start in range");
  require(env.time_limit() >= 1, kHarness, "time limit >= 1");
  for (int s = 0; s < env.num_states(); ++s) {
    const auto actions = env.actions(aags::FiniteState{s});
    require(!actions.empty(), kHarness, "every state has an action");
    for (const aags::Action a : actions) {
      double total = 0.0;
      for (const aags::FiniteOutcome& o : env.outcomes(s, a)) {
        require(o.probability > 0.0 && o.probability <= 1.0, kHarness, "outcome probabilities in (0, 1]");
        require(o.next >= 0 && o.next < env.num_states(), kHarness, "successors in range");
        require(o.reward >= bounds.min && o.reward <= bounds.max, kHarness, "rewards inside the declared bounds");
        total += o.probability;
      }
      require(std::abs(total - 1.0) <= 1e-9, kHarness, "probabilities sum to 1");
    }
  }
  aags::Rng rng(1);
  const aags::FiniteState start = env.initial_state();
  for (const aags::Action a : env.actions(start)) {
    const aags::Transition<aags::FiniteState> t = env.step(start, a, rng);
    bool listed = false;
    for (const auto& o : env.transitions(start, a)) {
      listed = listed || (o.next == t.next && o.reward == t.reward && o.terminal == t.terminal);
    }
    require(listed, kHarness, "step() samples a listed outcome");
  }
}

template <class Config, class Build>
void check_environment(const char* name, const aags::params::Table<Config>& table, Build build,
                       const nlohmann::json& document) {
  Config config;
  try {
    config = table.from_json(document);
  } catch (const aags::InvalidArgument& error) {
    require(std::string(error.what()).find(std::string(name) + " env-config") != std::string::npos, kHarness,
            "a message names the environment");
    return;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s threw something other than aags::InvalidArgument: %s\n", kHarness, name, error.what());
    std::abort();
  }
  try {
    table.validate(config);
    const nlohmann::json written = table.to_json(config);
    require(written.size() == table.entries().size(), kHarness, "to_json writes every key of the table");
    require(table.to_json(table.from_json(written)) == written, kHarness, "from_json(to_json(c)) == c");
    const aags::FiniteMdp env = build(config);
    check_mdp(env);
    const aags::FiniteMdp again = aags::make_textbook(name, env.to_json());
    require(again.num_states() == env.num_states() && again.to_json() == env.to_json() &&
                again.initial_state() == env.initial_state() && again.time_limit() == env.time_limit(),
            kHarness, "make_textbook(name, env.to_json()) rebuilds the environment");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s: a config that from_json accepted failed later: %s\n", kHarness, name, error.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json document;
  try {
    document = aags::experiment::parse_json_text("CONFIG", "fuzz input",
                                                 std::string(reinterpret_cast<const char*>(data), size));
  } catch (const aags::InvalidArgument&) {
    return 0;
  }
  check_environment("frozenlake", aags::FrozenLakeConfig::parameters(), &aags::build_frozenlake, document);
  check_environment("gambler", aags::GamblerConfig::parameters(), &aags::build_gambler, document);
  check_environment("riverswim", aags::RiverSwimConfig::parameters(), &aags::build_riverswim, document);
  check_environment("sixarms", aags::SixArmsConfig::parameters(), &aags::build_sixarms, document);
  check_environment("cliff", aags::CliffConfig::parameters(), &aags::build_cliff, document);
  check_environment("corridor", aags::CorridorConfig::parameters(), &aags::build_corridor, document);
  return 0;
}
