// libFuzzer harness: every parameter table (aags/params.hpp) fed arbitrary JSON.
//
// The input is the bytes of a JSON document, parsed the way the CLI does
// (aags::experiment::parse_json_text). The document goes to the from_json of every planner
// table (AagsConfig, GbopConfig, UctConfig) and every environment table (SailingConfig;
// GridConfig with the grid world's and the tunnel's defaults). Each must either throw
// aags::InvalidArgument (any other exception, a crash, a sanitizer report or a hang is a
// finding) or return a config that
//   * passes validate(),
//   * round-trips: from_json(to_json(c)) has the same to_json (same key set, same values),
//   * writes every key of its table.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#include "aags/env/grid_world.hpp"
#include "aags/env/sailing.hpp"
#include "aags/error.hpp"
#include "aags/experiment/files.hpp"
#include "aags/planners/aags_config.hpp"
#include "aags/planners/gbop_config.hpp"
#include "aags/planners/uct_config.hpp"
#include "fuzz_input.hpp"

namespace {

using aags::fuzz::require;
constexpr const char* kHarness = "param_table_fuzz";

template <class Config>
void check_table(const char* what, const aags::params::Table<Config>& table, const nlohmann::json& document,
                 const Config& defaults = Config{}) {
  try {
    const Config config = table.from_json(document, defaults);
    table.validate(config);  // throws (and so aborts below) if from_json let a bad value through
    const nlohmann::json written = table.to_json(config);
    require(written.size() == table.entries().size(), kHarness, "to_json writes every key of the table");
    const nlohmann::json again = table.to_json(table.from_json(written, defaults));
    require(again == written, kHarness, "from_json(to_json(c)) == c");
  } catch (const aags::InvalidArgument& error) {
    const std::string message = error.what();
    require(!message.empty(), kHarness, "an InvalidArgument carries a message");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s threw something other than aags::InvalidArgument: %s\n", kHarness, what, error.what());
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
  check_table("AagsConfig", aags::AagsConfig::parameters(), document);
  check_table("GbopConfig", aags::GbopConfig::parameters(), document);
  check_table("UctConfig", aags::UctConfig::parameters(), document);
  check_table("SailingConfig", aags::SailingConfig::parameters(), document);
  check_table("GridConfig", aags::GridConfig::parameters(), document);
  check_table("GridConfig (tunnel)", aags::GridConfig::parameters(), document, aags::grid_tunnel_config());
  return 0;
}
