// `aags merge OUT DIR...`: merges the shard directories of one study.
#include <filesystem>
#include <string>
#include <vector>

#include "aags/experiment/runner.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace aags::cli {

void add_merge_command(CLI::App& app) {
  struct Arguments {
    std::string out;
    std::vector<std::string> dirs;
  };
  auto args = std::make_shared<Arguments>();
  CLI::App* command = app.add_subcommand(
      "merge", "Merge shard directories of one study (same config.json, no record twice) into OUT");
  command->add_option("OUT", args->out, "New output directory")->required();
  command->add_option("DIR", args->dirs, "Shard directories written by `aags experiment --shard I/N`")->required();
  command->callback([args] {
    std::vector<std::filesystem::path> dirs(args->dirs.begin(), args->dirs.end());
    const std::size_t records = experiment::merge_studies(args->out, dirs, {.out_dir = "OUT", .dirs = "DIR"});
    print_json_line({{"out", args->out}, {"records", records}, {"merged_dirs", dirs.size()}});
  });
}

}  // namespace aags::cli
