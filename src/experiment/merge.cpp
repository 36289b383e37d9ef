// Merging the shard directories of one study (include/aags/experiment/runner.hpp).
#include <map>

#include "aags/error.hpp"
#include "aags/experiment/files.hpp"
#include "aags/experiment/runner.hpp"
#include "study_directory.hpp"

namespace aags::experiment {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// label -> position in the config's "planners" list (the order of the merged records).
std::map<std::string, std::size_t> entry_order_of(const json& config, const fs::path& dir) {
  std::map<std::string, std::size_t> entry_order;
  const auto planners = config.find("planners");
  if (planners == config.end() || !planners->is_array()) {
    throw_invalid("config.json", (dir / "config.json").string(), "expected a study config with a \"planners\" list");
  }
  for (const json& entry : *planners) {
    if (!entry.is_object() || !entry.contains("label") || !entry["label"].is_string()) {
      throw_invalid("config.json", (dir / "config.json").string(), "expected planner entries with a \"label\"");
    }
    entry_order.emplace(entry["label"].get<std::string>(), entry_order.size());
  }
  return entry_order;
}

// Writes episodes/, trials.jsonl and, last, config.json into out_dir.
void write_merged(const fs::path& out_dir, const std::vector<fs::path>& dirs, const json& config,
                  const std::map<std::pair<int, std::size_t>, json>& merged, const MergeNames& names) {
  for (const fs::path& dir : dirs) {
    if (!fs::is_directory(dir / "episodes")) continue;
    fs::create_directories(out_dir / "episodes");
    for (const auto& file : fs::directory_iterator(dir / "episodes")) {
      if (!file.is_regular_file()) continue;
      write_file_atomically(names.out_dir, out_dir / "episodes" / file.path().filename(),
                            read_text_file(names.dirs, file.path()));
    }
  }
  std::string lines;
  for (const auto& [key, record] : merged) lines += record.dump() + "\n";
  write_file_atomically(names.out_dir, out_dir / "trials.jsonl", lines);
  write_file_atomically(names.out_dir, out_dir / "config.json", config.dump(2) + "\n");
}

}  // namespace

std::size_t merge_studies(const fs::path& out_dir, const std::vector<fs::path>& dirs, const MergeNames& names) {
  if (dirs.empty()) throw_invalid(names.dirs, "(none)", "expected at least one study directory to merge");
  const json config = read_config_file(dirs.front());
  const std::map<std::string, std::size_t> entry_order = entry_order_of(config, dirs.front());

  std::map<std::pair<int, std::size_t>, json> merged;
  // Per entry, the params (seed aside) of its first record and where it came from: shards
  // run by builds with other defaults hold the same config but not the same planners.
  std::map<std::string, std::pair<json, fs::path>> entry_params;
  for (const fs::path& dir : dirs) {
    if (read_config_file(dir) != config) {
      throw_invalid(names.dirs, dir.string(), "its config.json differs from that of " + dirs.front().string() + ": not shards of one study");
    }
    for (json& record : read_trials(dir)) {
      const auto [trial, label] = record_key(record);
      const auto order = entry_order.find(label);
      if (order == entry_order.end()) throw_invalid("label", label, "a record whose label is not in config.json (in " + dir.string() + ")");
      json params = params_but_seed(record);
      const auto [first, inserted] = entry_params.try_emplace(label, params, dir);
      if (!inserted && first->second.first != params) {
        throw_invalid(names.dirs, dir.string(),
                      "the record of trial " + std::to_string(trial) + ", label \"" + label +
                          "\" holds planner params other than those of the same entry in " + first->second.second.string() +
                          " (" + first_params_difference(params, first->second.first, {"here", "there"}) +
                          "): shards run by builds with other defaults; rerun this shard with the other's build");
      }
      if (!merged.emplace(std::pair{trial, order->second}, std::move(record)).second) {
        throw_invalid("record", "trial " + std::to_string(trial) + " label \"" + label + "\"",
                      "appears twice among the merged directories (overlapping shards?)");
      }
    }
  }

  create_output_directory(names.out_dir, out_dir);
  std::error_code error;
  if (fs::exists(fs::symlink_status(out_dir / "trials.jsonl", error)) ||
      fs::exists(fs::symlink_status(out_dir / "config.json", error))) {
    throw_invalid(names.out_dir, out_dir.string(), "already holds a study; merge into a new directory");
  }
  // config.json comes last: until it exists, out_dir is not a study (a failure leaves none).
  try {
    write_merged(out_dir, dirs, config, merged, names);
  } catch (const fs::filesystem_error& failure) {
    fs::remove(out_dir / "trials.jsonl", error);
    throw_io_error(names.out_dir, out_dir.string(), failure.what());
  } catch (const InvalidArgument&) {
    fs::remove(out_dir / "trials.jsonl", error);
    throw;
  } catch (const IoError&) {
    fs::remove(out_dir / "trials.jsonl", error);
    throw;
  }
  return merged.size();
}

}  // namespace aags::experiment
