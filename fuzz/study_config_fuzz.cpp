// libFuzzer harness: the config readers a user reaches with a JSON file.
//
// The input is the bytes of a config file. They are parsed as JSON the way the CLI does
// (aags::experiment::parse_json_text: malformed JSON is an InvalidArgument with line and
// column, exit 2), then handed to
//   * aags::experiment::StudyConfig::from_json (the study reader of `aags experiment`, which
//     also runs make_env on env_config and each planner's from_json on its params);
//   * aags::make_env for every environment name, with the whole document as its config
//     (the readers behind --env-config);
//   * aags::resolved_planner_config for every planner name (the readers behind
//     --planner-config).
// A study of an external model ("env": "PREFIX:...", aags/experiment/external_model.hpp)
// takes the reader's other path (its "start", no "seed" check, "steps" required without a
// time limit): "python:..." has no provider here (the Python package registers it), so it is
// refused with the library's message; "model:..." has a stand-in provider (below) that
// accepts what the Python one would check in Python, so the rest of the path is fuzzed.
// Each call must return or throw aags::InvalidArgument: any other exception, a crash, a
// sanitizer report or a hang (libFuzzer -timeout) is a finding. What parses must be
// stable: StudyConfig::from_json(config.to_json()) gives the same resolved config
// (study.hpp), and a resolved planner config resolves to itself.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "aags/env/factory.hpp"
#include "aags/error.hpp"
#include "aags/experiment/external_model.hpp"
#include "aags/experiment/files.hpp"
#include "aags/experiment/study.hpp"
#include "aags/params.hpp"
#include "aags/planners/planner_registry.hpp"
#include "fuzz_input.hpp"

namespace {

using aags::fuzz::require;
constexpr const char* kHarness = "study_config_fuzz";

// Runs fn; InvalidArgument is an accepted outcome, any other exception aborts.
template <class Fn>
void expect_ok_or_invalid(const char* what, Fn&& fn) {
  try {
    fn();
  } catch (const aags::InvalidArgument&) {
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s threw something other than aags::InvalidArgument: %s\n", kHarness, what,
                 error.what());
    std::abort();
  }
}

// "model:NAME": env_config keys "time_limit" (an int >= 1: the model's time limit) and "x"
// only; any start.
class StandInModels final : public aags::experiment::ExternalModels {
 public:
  std::optional<int> check(const aags::experiment::StudyConfig& config) const override {
    aags::params::check_keys(config.env_config, {"time_limit", "x"}, "env_config.");
    const auto limit = config.env_config.find("time_limit");
    if (limit == config.env_config.end()) return std::nullopt;
    if (!limit->is_number_integer() || limit->get<long long>() < 1 || limit->get<long long>() > 1000) {
      aags::throw_invalid("env_config.time_limit", limit->dump(), "expected an int in 1..1000");
    }
    return limit->get<int>();
  }
  nlohmann::json run_job(const aags::experiment::StudyConfig&, int, std::size_t, bool, nlohmann::json*, bool) const override {
    return nullptr;  // not run by the harness
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool registered = [] {
    aags::experiment::register_external_models("model", std::make_shared<StandInModels>());
    return true;
  }();
  (void)registered;
  nlohmann::json document;
  bool parsed = false;
  expect_ok_or_invalid("parse_json_text", [&] {
    document = aags::experiment::parse_json_text("CONFIG", "fuzz input",
                                                 std::string(reinterpret_cast<const char*>(data), size));
    parsed = true;
  });
  if (!parsed) return 0;

  expect_ok_or_invalid("StudyConfig::from_json", [&] {
    const auto config = aags::experiment::StudyConfig::from_json(document);
    const nlohmann::json resolved = config.to_json();
    const nlohmann::json again = aags::experiment::StudyConfig::from_json(resolved).to_json();
    require(again == resolved, kHarness, "from_json(to_json()) reproduces the resolved study config");
  });

  if (!document.is_object()) return 0;
  for (std::string_view env : aags::environment_names()) {
    expect_ok_or_invalid("make_env", [&] { (void)aags::make_env(env, document); });
  }
  for (std::string_view planner : aags::planner_names()) {
    expect_ok_or_invalid("resolved_planner_config", [&] {
      const nlohmann::json resolved = aags::resolved_planner_config(planner, document);
      require(aags::resolved_planner_config(planner, resolved) == resolved, kHarness,
              "a resolved planner config resolves to itself");
    });
  }
  return 0;
}
