// Every user input of the `aags` tool is validated (docs/INPUTS.md): one table of
// command line -> expected exit code and message parts, run through the real binary, plus
// the output guarantees: a failing run never touches existing results, a write that fails
// (full disk, file-size limit, closed pipe) is reported with exit 2 and resumes cleanly.
#include <signal.h>
#include <sys/resource.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/experiment/files.hpp"
#include "aags/experiment/runner.hpp"
#include "cli_runner.hpp"

namespace fs = std::filesystem;
using aags::testing_cli::CliRun;
using aags::testing_cli::run_cli;
using aags::testing_cli::run_cli_argv;
using nlohmann::json;
using testing::HasSubstr;

namespace {

using aags::testing_cli::read_file;

void write_file(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// Every file under `dir` with its bytes.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    files[fs::relative(entry.path(), dir).string()] = entry.is_regular_file() ? read_file(entry.path()) : "(dir)";
  }
  return files;
}

// The records of a study without their wall times, sorted.
std::multiset<std::string> record_set(const fs::path& dir) {
  std::multiset<std::string> set;
  for (json record : aags::experiment::read_trials(dir)) {
    record.erase("decision_seconds");
    set.insert(record.dump());
  }
  return set;
}

class CliValidation : public testing::Test {
 protected:
  // One scratch directory for the suite: fixture files and a finished smoke study.
  static void SetUpTestSuite() {
    scratch_ = fs::temp_directory_path() / ("aags_cli_validation_" + std::to_string(::getpid()));
    fs::remove_all(scratch_);
    fs::create_directories(scratch_ / "emptydir");
    const fs::path s = scratch_;
    fs::copy_file(smoke(), s / "smoke.json");
    write_file(s / "file", "not a directory\n");
    write_file(s / "bad_syntax.json", "{\n  \"env\": \"sailing\",\n  \"trials\": 4,,\n  \"master_seed\": 1\n}\n");
    write_file(s / "array.json", "[1, 2]");
    const CliRun study = run_cli("experiment " + smoke() + " --out " + (s / "study").string() + " --threads 2 --quiet");
    ASSERT_EQ(study.exit_code, 0) << study.err;
    // Damaged copies of the study directory, one defect each.
    fs::create_directories(s / "bad_config_json");
    write_file(s / "bad_config_json" / "config.json", "{\n  \"trials\": 4\n");
    fs::create_directories(s / "config_without_fields");
    write_file(s / "config_without_fields" / "config.json", "{}\n");
    write_file(s / "config_without_fields" / "trials.jsonl", "");
    fs::create_directories(s / "record_without_fields");
    fs::copy_file(s / "study" / "config.json", s / "record_without_fields" / "config.json");
    write_file(s / "record_without_fields" / "trials.jsonl", "{\"trial\": 0, \"label\": \"UCT\"}\n");
    fs::create_directories(s / "malformed_record");
    fs::copy_file(s / "study" / "config.json", s / "malformed_record" / "config.json");
    write_file(s / "malformed_record" / "trials.jsonl", "{\"trial\": 0, \"label\": \"UCT\"}\n{\"trial\": 1,\n");
    fs::create_directories(s / "duplicate_record");
    fs::copy_file(s / "study" / "config.json", s / "duplicate_record" / "config.json");
    {
      const std::string records = read_file(s / "study" / "trials.jsonl");
      write_file(s / "duplicate_record" / "trials.jsonl", records + records.substr(0, records.find('\n') + 1));
    }
    fs::create_directories(s / "records_on_device");
    fs::copy_file(s / "study" / "config.json", s / "records_on_device" / "config.json");
    fs::create_symlink("/dev/full", s / "records_on_device" / "trials.jsonl");
    fs::copy(s / "study", s / "csv_on_full_disk", fs::copy_options::recursive);
    fs::create_symlink("/dev/full", s / "csv_on_full_disk" / "summary.csv");
  }
  static void TearDownTestSuite() { fs::remove_all(scratch_); }

  static std::string smoke() { return std::string(AAGS_SOURCE_DIR) + "/configs/smoke.json"; }

  // "$S" -> the scratch directory.
  static std::string expand(std::string text) {
    for (std::size_t at = text.find("$S"); at != std::string::npos; at = text.find("$S", at)) {
      text.replace(at, 2, scratch_.string());
    }
    return text;
  }

  static fs::path scratch_;
};

fs::path CliValidation::scratch_;

struct Case {
  std::string arguments;  // through the shell; "$S" is the scratch directory
  int exit_code;
  std::vector<std::string> message;  // substrings of stderr
};

// The study config of configs/smoke.json with one change, inline.
std::string inline_study(const std::string& env_config, const std::string& planners, const std::string& extra = "") {
  return "'{\"env\": \"sailing\", \"env_config\": " + env_config + ", \"trials\": 2, \"master_seed\": 1" + extra +
         ", \"planners\": " + planners + "}'";
}

const std::string kUct = R"([{"label": "UCT", "planner": "uct", "params": {"budget": 10, "horizon": 5}}])";

// The table of docs/INPUTS.md, row by row (keep the two in step).
std::vector<Case> validation_cases() {
  const std::string out = " --out $S/never";  // must never be created by a failing run
  const std::string small = R"({"size": 8})";
  return {
      // --- command line in general (CLI11) ---
      {"", 2, {"A subcommand is required"}},
      {"belief --counts 1,2 --bogus", 2, {"--bogus"}},
      {"bogus", 2, {"subcommand = bogus is invalid", "expected one of belief, confidence"}},
      {"plann --env grid_world", 2, {"subcommand = plann", "did you mean \"plan\""}},
      {"--help > /dev/full", 2, {"cannot write to standard output"}},
      {"simulate --help > /dev/full", 2, {"cannot write to standard output"}},
      // --- aags belief ---
      {"belief", 2, {"--counts", "required"}},
      {"belief --counts 1,x", 2, {"--counts = 1,x", "bad element \"x\""}},
      {"belief --counts ''", 2, {"--counts", "comma-separated list"}},
      {"belief --counts 0,0", 2, {"--counts", "more than 0"}},
      {"belief --counts 18446744073709551615,1", 2, {"--counts", "at most 2^64 - 1"}},
      {"belief --counts 1,2 --epsilon 0", 2, {"--epsilon = 0", "(0, 1]"}},
      {"belief --counts 1,2 --epsilon abc", 2, {"--epsilon"}},
      {"belief --counts 1,2 --confidence-model papr", 2, {"--confidence-model = papr", "did you mean \"paper\""}},
      {"belief --counts 1,2 --confidence 1.5", 2, {"--confidence = 1.5", "[0, 1]"}},
      {"belief --counts 1,2 --dist2belief lsq", 2, {"--dist2belief = lsq", "nonneg"}},
      {"belief --counts 1,2 --k-max 1", 2, {"--k-max = 1", "2..16"}},
      {"belief --counts 1,2 --values 0", 2, {"--values = 0", "one value per count"}},
      {"belief --counts 1,2 --values 0,nan", 2, {"--values", "non-finite"}},
      {"belief --counts 1,2 --values 0,1 --vmin=-inf", 2, {"--vmin = -inf", "finite"}},
      {"belief --counts 1,2 --values 0,1 --vmin 0.5", 2, {"--vmin = 0.5", "every value"}},
      {"belief --counts 1,2 --vmax 3", 2, {"--vmax", "only allowed together with --values"}},
      {"belief --counts 1,2 > /dev/full", 2, {"cannot write to standard output", "No space left on device"}},
      // --- aags confidence ---
      {"confidence --model paper --epsilon 0.2", 2, {"--samples/--confidence", "neither given"}},
      {"confidence --model paper --epsilon 0.2 --samples 3 --confidence 0.9", 2, {"both given"}},
      {"confidence --model papr --epsilon 0.2 --samples 3", 2, {"--model = papr", "did you mean \"paper\""}},
      {"confidence --model paper --epsilon 1.5 --samples 3", 2, {"--epsilon = 1.5", "(0, 1]"}},
      {"confidence --model paper --epsilon 0.2 --samples=-1", 2, {"--samples = -1", ">= 0"}},
      {"confidence --model paper --epsilon 0.2 --samples 3 --outcomes 0", 2, {"--outcomes = 0", ">= 1"}},
      {"confidence --model paper --epsilon 0.2 --confidence 2", 2, {"--confidence = 2", "[0, 1]"}},
      {"confidence --model paper --epsilon 0.2 --samples 3 > /dev/full", 2, {"cannot write to standard output"}},
      // --- aags calibrate ---
      {"calibrate", 2, {"--out/--report", "neither given"}},
      {"calibrate --report --out $S/t.csv", 2, {"excludes"}},
      {"calibrate --report --seed x", 2, {"--seed = x", "whole number"}},
      {"calibrate --out $S/t.csv --trials 0", 2, {"--trials = 0", ">= 1"}},
      {"calibrate --out $S/t.csv --json", 2, {"--json", "--report only"}},
      {"calibrate --out $S/file/t.csv --trials 1", 2, {"--out = $S/file/t.csv", "existing directory"}},
      {"calibrate --out $S/emptydir --trials 1", 2, {"--out", "not a directory"}},
      {"calibrate --out /dev/full --seed 5 --trials 1", 2, {"--out = /dev/full", "No space left on device"}},
      // --- aags simulate (and the environment configs of every command) ---
      {"simulate", 2, {"--env", "required"}},
      {"simulate --env sailng", 2, {"env = sailng", "did you mean \"sailing\""}},
      {"simulate --env sailing --env-config '{\"sise\": 5}'", 2, {"sailing env-config", "sise = 5", "did you mean \"size\""}},
      {"simulate --env grid_world --env-config '{\"slip\": 0.1}'", 2, {"grid_world env-config", "did you mean \"slip_prob\""}},
      {"simulate --env sailing --env-config '{\"size\": \"big\"}'", 2, {"size = \"big\"", "integer"}},
      {"simulate --env sailing --env-config '{\"size\": 1}'", 2, {"size = 1", ">= 2"}},
      {"simulate --env sailing --env-config '{\"wind_change_prob\": 1.5}'", 2, {"wind_change_prob = 1.5", "[0, 1]"}},
      {"simulate --env sailing --env-config '{\"start\": [1, 2]}'", 2, {"start", "[x, y, heading]"}},
      {"simulate --env grid_world --env-config '{\"goal\": [99, 0]}'", 2, {"goal[0] (x) = 99"}},
      {"simulate --env sailing --env-config '{\"seed\": -1}'", 2, {"seed = -1", "non-negative"}},
      {"simulate --env sailing --env-config '[1]'", 2, {"env-config = [1]", "JSON object"}},
      {"simulate --env sailing --env-config '{\"size\": 5,}'", 2, {"inline JSON", "malformed JSON at line 1, column 12"}},
      {"simulate --env sailing --env-config '{\"size\": 1e999}'", 2, {"inline JSON", "a JSON number is out of range"}},
      {"simulate --env sailing --env-config $S/missing.json", 2, {"--env-config = $S/missing.json", "No such file or directory"}},
      {"simulate --env sailing --env-config $S/emptydir", 2, {"--env-config", "Is a directory"}},
      {"simulate --env sailing --seed -1", 2, {"--seed = -1", "whole number"}},
      {"simulate --env sailing --steps 0", 2, {"--steps = 0", "1..1000000"}},
      {"simulate --env sailing --steps 2000000", 2, {"--steps = 2000000", "1..1000000"}},
      {"simulate --env sailing --actions 0,9", 2, {"--actions", "not an action"}},
      {"simulate --env sailing --actions 0 --steps 3", 2, {"--actions/--steps", "not both"}},
      {"simulate --env grid_world --steps 5 --json > /dev/full", 2, {"cannot write to standard output"}},
      // the textbook environments' configs (aags/env/textbook.hpp)
      {"simulate --env frozenlake --env-config '{\"map\": \"5x5\"}'", 2, {"frozenlake env-config: map = \"5x5\" is invalid", "\"4x4\", \"8x8\""}},
      {"simulate --env frozenlake --env-config '{\"map\": [\"SF\", \"G\"]}'", 2, {"map = [\"SF\",\"G\"] is invalid", "rows of equal length"}},
      {"simulate --env frozenlake --env-config '{\"map\": [\"SF\", \"FF\"]}'", 2, {"map = ", "at least one G"}},
      {"simulate --env frozenlake --env-config '{\"map\": [\"SG\", \"SF\"]}'", 2, {"map = ", "exactly one S"}},
      {"simulate --env frozenlake --env-config '{\"map\": [\"SX\", \"FG\"]}'", 2, {"map = ", "only the letters S, F, H, G"}},
      {"simulate --env frozenlake --env-config '{\"slippery\": 1}'", 2, {"slippery = 1", "true or false"}},
      {"simulate --env frozenlake --env-config '{\"time_limit\": 0}'", 2, {"time_limit = 0", ">= 1"}},
      {"simulate --env frozenlake --env-config '{\"is_slippery\": true}'", 2, {"is_slippery = true", "allowed keys: map, slippery"}},
      {"simulate --env gambler --env-config '{\"p_heads\": 1}'", 2, {"gambler env-config: p_heads = 1 is invalid", "(0, 1)"}},
      {"simulate --env gambler --env-config '{\"start\": 0}'", 2, {"start = 0 is invalid", "1..goal-1 = 1..99"}},
      {"simulate --env gambler --env-config '{\"goal\": 16, \"start\": 16}'", 2, {"start = 16 is invalid", "1..15"}},
      {"simulate --env gambler --env-config '{\"goal\": 1}'", 2, {"goal = 1 is invalid", "2..1000"}},
      {"simulate --env riverswim --env-config '{\"states\": 1}'", 2, {"riverswim env-config: states = 1", "2..4096"}},
      {"simulate --env sixarms --env-config '{\"arms\": 6}'", 2, {"sixarms env-config: arms = 6", "unknown key"}},
      {"simulate --env cliff --env-config '{\"slip\": 1.5}'", 2, {"cliff env-config: slip = 1.5", "[0, 1]"}},
      {"simulate --env corridor --env-config '{\"reward_min\": -0.5}'", 2, {"corridor env-config: reward_min = -0.5", "<= -1"}},
      {"simulate --env corridor --env-config '{\"push\": 1}'", 2, {"push = 1", "[0, 1)"}},
      {"simulate --env corridor --env-config '{\"cells\": 1}'", 2, {"cells = 1", "2..4096"}},
      {"simulate --env frozenlake --actions 0,4", 2, {"--actions", "not an action of frozenlake"}},
      {"simulate --env frozenlak", 2, {"env = frozenlak", "did you mean \"frozenlake\""}},
      // --- aags plan / run (planner configs) ---
      {"plan --env grid_world", 2, {"--planner", "required"}},
      {"plan --env grid_world --planner uctt", 2, {"--planner = \"uctt\"", "did you mean \"uct\""}},
      {"plan --env grid_world --planner uct --planner-config '{\"rolout\": 5}'", 2,
       {"uct config: rolout = 5 is invalid: unknown key", "allowed keys", "did you mean \"rollout\""}},
      {"plan --env grid_world --planner aags --planner-config '{\"alpah\": 0.5}'", 2, {"did you mean \"alpha\""}},
      {"plan --env grid_world --planner aags --planner-config '{\"confidence_model\": \"papr\"}'", 2,
       {"confidence_model = papr", "did you mean \"paper\""}},
      {"plan --env grid_world --planner gbop --planner-config '{\"budgett\": 5}'", 2, {"did you mean \"budget\""}},
      {"plan --env grid_world --planner uct --planner-config '{\"budget\": \"10\"}'", 2, {"budget = \"10\"", "integer"}},
      {"plan --env grid_world --planner uct --planner-config '{\"budget\": 10'", 2, {"malformed JSON at line 1, column 14"}},
      {"plan --env grid_world --planner uct --planner-config $S/array.json", 2, {"--planner-config", "JSON object"}},
      {"plan --env grid_world --planner aags --alpha nan", 2, {"--alpha = nan", "[0, 1]"}},
      {"plan --env grid_world --planner aags --alpha 1.5", 2, {"--alpha = 1.5", "[0, 1]"}},
      {"plan --env grid_world --planner uct --budget x", 2, {"--budget = x", "whole number"}},
      {"plan --env grid_world --planner uct --budget 0", 2, {"budget = 0"}},
      {"plan --env grid_world --planner uct --horizon 0", 2, {"horizon = 0"}},
      {"plan --env grid_world --planner uct --budget 10 --json > /dev/full", 2, {"cannot write to standard output"}},
      {"run --env grid_world --planner uct --budget 10 --episodes 0", 2, {"--episodes = 0", "1..100000000"}},
      {"run --env grid_world --planner uct --budget 10 --episodes 1000000000", 2, {"--episodes", "1..100000000"}},
      {"run --env grid_world --planner uct --budget 10 --env-config '{\"time_limit\": 3}' --json > /dev/full", 2,
       {"cannot write to standard output"}},
      // --- aags experiment: arguments ---
      {"experiment" + out, 2, {"CONFIG", "required"}},
      {"experiment $S/smoke.json", 2, {"--out", "required"}},
      {"experiment $S/missing.json" + out, 2, {"CONFIG = $S/missing.json", "No such file or directory"}},
      {"experiment $S/emptydir" + out, 2, {"CONFIG", "Is a directory"}},
      {"experiment $S/bad_syntax.json" + out, 2, {"CONFIG = file $S/bad_syntax.json", "malformed JSON at line 3, column 15"}},
      {"experiment $S/array.json" + out, 2, {"config = [1,2]", "JSON object"}},
      {"experiment $S/smoke.json --out $S/file/sub", 2, {"--out = $S/file/sub", "can be created", "Not a directory"}},
      {"experiment $S/smoke.json --out /proc/aags_cannot_exist", 2, {"--out = /proc/aags_cannot_exist", "can be created"}},
      {"experiment $S/smoke.json --out ''", 2, {"--out", "directory path"}},
      {"experiment $S/smoke.json --threads -1" + out, 2, {"--threads = -1", "1..1024"}},
      {"experiment $S/smoke.json --threads 5000" + out, 2, {"--threads = 5000", "1..1024"}},
      {"experiment $S/smoke.json --threads x" + out, 2, {"--threads"}},
      {"experiment $S/smoke.json --shard 1/0" + out, 2, {"--shard = 1/0", "0 <= I < N"}},
      {"experiment $S/smoke.json --shard 3/3" + out, 2, {"--shard = 3/3"}},
      {"experiment $S/smoke.json --trials 0" + out, 2, {"--trials = 0", "positive"}},
      {"experiment $S/smoke.json --trials 200000000" + out, 2, {"trials = 200000000", "1..100000000"}},
      {"experiment $S/smoke.json --out $S/study", 2, {"--out = $S/study", "already holds a study", "--resume"}},
      {"experiment $S/smoke.json --out $S/records_on_device --resume", 2, {"trials.jsonl", "regular file"}},
      {"experiment $S/smoke.json --out $S/malformed_record --resume", 2, {"line 2", "expected a trial record"}},
      {"experiment $S/smoke.json --quiet --out $S/stdout_full > /dev/full", 2, {"cannot write to standard output"}},
      // --- aags experiment: the study config ---
      {"experiment '{\"env\": \"sailing\"}'" + out, 2, {"trials = (missing)", "required"}},
      {"experiment " + inline_study(small, kUct, ", \"trails\": 3") + out, 2, {"trails", "did you mean \"trials\""}},
      {"experiment " + inline_study(small, kUct, ", \"description\": 5") + out, 2, {"description = 5", "string"}},
      {"experiment " + inline_study(small, kUct, ", \"steps\": 0") + out, 2, {"steps = 0", "1..100000000"}},
      {"experiment " + inline_study(small, kUct, ", \"steps\": 1.5") + out, 2, {"steps = 1.5", "integer"}},
      {"experiment " + inline_study(R"({"size": 8, "time_limit": 200000000})", kUct) + out, 2,
       {"steps = (missing: the environment's time_limit 200000000)", "give \"steps\""}},
      {"experiment '{\"env\": \"sailing\", \"trials\": 2, \"master_seed\": -1, \"planners\": " + kUct + "}'" + out, 2,
       {"master_seed = -1", "non-negative"}},
      {"experiment '{\"env\": \"sailng\", \"trials\": 2, \"master_seed\": 1, \"planners\": " + kUct + "}'" + out, 2,
       {"env = sailng", "did you mean \"sailing\""}},
      {"experiment " + inline_study(R"({"sise": 8})", kUct) + out, 2, {"sise", "did you mean \"size\""}},
      {"experiment " + inline_study(R"({"size": 8, "seed": 3})", kUct) + out, 2, {"env_config.seed", "derived"}},
      {"experiment " + inline_study("[8]", kUct) + out, 2, {"env_config = [8]", "JSON object"}},
      {"experiment " + inline_study(small, "[]") + out, 2, {"planners = []", "non-empty array"}},
      {"experiment " + inline_study(small, R"([{"planner": "uctt"}])") + out, 2,
       {"planners[0].planner = \"uctt\"", "did you mean \"uct\""}},
      {"experiment " + inline_study(small, R"([{"planner": "uct", "lable": "U"}])") + out, 2,
       {"planners[0].lable", "did you mean \"label\""}},
      {"experiment " + inline_study(small, R"([{"label": "U"}])") + out, 2, {"planners[0].planner = (missing)"}},
      {"experiment " + inline_study(small, R"([{"planner": "uct", "label": ""}])") + out, 2, {"planners[0].label = \"\""}},
      {"experiment " + inline_study(small, R"([{"planner": "uct", "params": {"rolout": 5}}])") + out, 2,
       {"planners[0].params (entry \"uct\")", "did you mean \"rollout\""}},
      {"experiment " + inline_study(small, R"([{"planner": "uct", "params": {"seed": 5}}])") + out, 2,
       {"planners[0].params.seed", "derived"}},
      {"experiment " + inline_study(small, R"([{"planner": "aags", "sweep": {"alpah": [0, 1]}}])") + out, 2,
       {"planners[0].params (entry \"aags alpah=0\")", "did you mean \"alpha\""}},
      {"experiment " + inline_study(small, R"([{"planner": "aags", "sweep": {"alpha": []}}])") + out, 2,
       {"planners[0].sweep.alpha = []", "non-empty array"}},
      {"experiment " + inline_study(small, R"([{"planner": "aags", "sweep": {}}])") + out, 2,
       {"planners[0].sweep = {}", "non-empty object"}},
      {"experiment " + inline_study(small, R"([{"planner": "aags", "sweep": {"alpha": [0, 1.5]}}])") + out, 2,
       {"entry \"aags alpha=1.5\"", "alpha = 1.5"}},
      {"experiment " + inline_study(small, R"([{"planner": "aags", "sweep": {"alpha": ["high"]}}])") + out, 2,
       {"alpha = \"high\"", "number"}},
      {"experiment " + inline_study(small, R"([{"planner": "aags", "params": {"alpha": 0}, "sweep": {"alpha": [1]}}])") +
           out,
       2,
       {"planners[0].sweep.alpha", "one place"}},
      {"experiment " + inline_study(small, R"([{"planner": "uct"}, {"planner": "uct"}])") + out, 2,
       {"planners[1].label = \"uct\"", "distinct"}},
      {"experiment " + inline_study(small, R"([{"planner": "uct", "label": "A b"}, {"planner": "uct", "label": "A  b"}])") +
           out,
       2,
       {"planners[1].label = \"A  b\"", "file name A_b"}},
      {"experiment " + inline_study(small, R"([{"planner": "aags", "sweep": {"alpha": [)" + [] {
         std::string values;
         for (int i = 0; i <= 100; ++i) values += (i ? ", " : "") + std::to_string(i / 100.0);
         return values;
       }() + R"(], "horizon": [)" + [] {
         std::string values;
         for (int i = 1; i <= 100; ++i) values += (i > 1 ? ", " : "") + std::to_string(i);
         return values;
       }() + "]}}]") + out,
       2,
       {"planners[0].sweep", "more than 10000 entries"}},
      // --- aags report ---
      {"report", 2, {"DIR", "required"}},
      {"report $S/missing", 2, {"directory = $S/missing", "config.json"}},
      {"report $S/bad_config_json", 2, {"config.json", "malformed JSON at line 3, column 1"}},
      {"report $S/config_without_fields", 2, {"expected the files written by aags experiment"}},
      {"report $S/record_without_fields", 2, {"expected the files written by aags experiment", "total_reward"}},
      {"report $S/malformed_record", 2, {"trials.jsonl line 2", "expected a trial record"}},
      {"report $S/records_on_device", 2, {"trials.jsonl", "regular file"}},
      {"report $S/duplicate_record", 2, {"record = trial", "appears twice in trials.jsonl"}},
      {"report $S/study --baseline UTC", 2, {"--baseline = UTC", "did you mean \"UCT\""}},
      {"report $S/csv_on_full_disk --csv", 2, {"--csv = $S/csv_on_full_disk/summary.csv", "No space left on device"}},
      {"report $S/study --json > /dev/full", 2, {"cannot write to standard output"}},
      // --- aags merge ---
      {"merge $S/merged", 2, {"DIR", "required"}},
      {"merge $S/merged $S/missing", 2, {"directory = $S/missing"}},
      {"merge $S/merged $S/study $S/study", 2, {"appears twice"}},
      {"merge $S/file/sub $S/study", 2, {"OUT = $S/file/sub", "can be created"}},
      {"merge $S/study $S/study", 2, {"OUT = $S/study", "already holds a study"}},
      {"merge $S/merged $S/study $S/config_without_fields", 2, {"differs"}},
      // --- aags submit (docs/CLUSTER.md; past the checks below it needs sbatch, or --dry-run) ---
      {"submit --out $S/never --shards 2", 2, {"CONFIG", "required"}},
      {"submit $S/smoke.json --shards 2", 2, {"--out", "required"}},
      {"submit $S/smoke.json --out $S/never", 2, {"--shards", "required"}},
      {"submit $S/smoke.json --out $S/never --shards 0", 2, {"--shards = 0", "1..100000"}},
      {"submit $S/smoke.json --out $S/never --shards 5", 2, {"--shards = 5", "at most the study's 4 trials"}},
      {"submit $S/smoke.json --out $S/never --shards 2 --threads 0", 2, {"--threads = 0", "1..1024"}},
      {"submit $S/smoke.json --out $S/never --shards 2 --trials 0", 2, {"--trials = 0", "positive"}},
      {"submit $S/smoke.json --out $S/never --shards 2 --scheduler slrum", 2,
       {"--scheduler = slrum", "slurm or pbs", "did you mean \"slurm\""}},
      {"submit $S/smoke.json --out $S/never --shards 2 --time 1h", 2, {"--time = \"1h\"", "HH:MM:SS"}},
      {"submit $S/smoke.json --out $S/never --shards 2 --mem 4X", 2, {"--mem = \"4X\"", "4G"}},
      {"submit $S/smoke.json --out $S/never --shards 2 --scheduler pbs --mem 4G", 2, {"--mem = \"4G\"", "4gb"}},
      {"submit $S/smoke.json --out $S/never --shards 2 --partition 'a b'", 2, {"--partition = \"a b\"", "without spaces"}},
      {"submit $S/smoke.json --out $S/never --shards 2 --account 'x\ny'", 2, {"--account = \"x\\ny\"", "control"}},
      {"submit $S/smoke.json --out $S/never --shards 2 --sbatch-arg=qos", 2,
       {"--sbatch-arg = \"qos\"", "starting with -", "--qos=high"}},
      {"submit $S/smoke.json --out $S/never%x --shards 2", 2, {"--out = \"$S/never%x\"", "no % or \\"}},
      {"submit $S/missing.json --out $S/never --shards 2", 2, {"CONFIG = $S/missing.json", "No such file or directory"}},
      {"submit '{\"env\": \"sailing\"}' --out $S/never --shards 1", 2, {"trials = (missing)", "required"}},
      {"submit $S/smoke.json --out $S/study --shards 2 --dry-run", 2, {"--out = $S/study", "already holds the merged study"}},
      {"submit $S/smoke.json --out $S/file --shards 2 --dry-run", 2, {"--out = $S/file", "expected a directory"}},
  };
}

TEST_F(CliValidation, EveryBadInputExitsTwoWithAMessageNamingIt) {
  const std::vector<Case> cases = validation_cases();
  for (const Case& c : cases) {
    const std::string arguments = expand(c.arguments);
    const CliRun r = run_cli(arguments);
    EXPECT_EQ(r.exit_code, c.exit_code) << "aags " << arguments << "\n" << r.err;
    EXPECT_EQ(r.out, "") << "aags " << arguments << ": nothing on stdout";
    const std::size_t lines = static_cast<std::size_t>(std::count(r.err.begin(), r.err.end(), '\n'));
    EXPECT_EQ(lines, 1u) << "aags " << arguments << ": one line on stderr\n" << r.err;
    for (const std::string& part : c.message) {
      EXPECT_THAT(r.err, HasSubstr(expand(part))) << "aags " << arguments;
    }
  }
  EXPECT_FALSE(fs::exists(scratch_ / "never")) << "a failing run created its output directory";
  EXPECT_FALSE(fs::exists(scratch_ / "merged")) << "a failing merge created its output directory";
  EXPECT_FALSE(fs::exists(scratch_ / "t.csv"));
  EXPECT_TRUE(fs::is_character_file("/dev/full"));  // written in place, never replaced
}

TEST_F(CliValidation, AFailingRunLeavesExistingResultsByteIdentical) {
  const fs::path dir = scratch_ / "kept";
  fs::copy(scratch_ / "study", dir, fs::copy_options::recursive);
  const auto before = snapshot(dir);
  ASSERT_TRUE(before.count("trials.jsonl"));
  json other = json::parse(read_file(smoke()));
  other["master_seed"] = 8;
  write_file(scratch_ / "other.json", other.dump());
  json bad = json::parse(read_file(smoke()));
  bad["planners"][0]["params"]["rolout"] = 5;
  write_file(scratch_ / "bad.json", bad.dump());
  const std::string d = " --out " + dir.string();
  for (const std::string& arguments :
       {"experiment " + (scratch_ / "bad.json").string() + d,                 // invalid config
        "experiment " + (scratch_ / "bad.json").string() + d + " --resume",  // invalid config, resuming
        "experiment " + (scratch_ / "bad_syntax.json").string() + d + " --resume",
        "experiment " + (scratch_ / "other.json").string() + d + " --resume",  // another study
        "experiment " + smoke() + d,                                          // without --resume
        "experiment " + smoke() + d + " --resume --trials 5",                 // another number of trials
        "experiment " + smoke() + d + " --resume --threads -1",
        "experiment " + smoke() + d + " --resume --shard 2/1",
        "merge " + dir.string() + " " + (scratch_ / "study").string(),
        "calibrate --out " + (dir / "trials.jsonl").string() + " --trials 0"}) {
    const CliRun r = run_cli(arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments << "\n" << r.err;
    EXPECT_EQ(snapshot(dir), before) << arguments;
  }
}

// With RLIMIT_FSIZE a write past the limit fails (EFBIG) as on a full disk, possibly after
// writing part of a line. The failure is reported; --resume drops the partial line and
// ends with the records of an uninterrupted run.
TEST_F(CliValidation, ARecordWriteThatFailsIsReportedAndTheRunResumes) {
  const fs::path dir = scratch_ / "limited";
  const std::size_t config_bytes = read_file(scratch_ / "study" / "config.json").size();
  const rlim_t limit = 2000;  // config.json and two records (about 800 bytes each) fit
  ASSERT_LT(config_bytes, limit);
  ASSERT_LT(limit, read_file(scratch_ / "study" / "trials.jsonl").size());
  const CliRun failed = run_cli_argv({"experiment", smoke(), "--out", dir.string(), "--threads", "1", "--quiet"}, [&] {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit cap{limit, limit};
    setrlimit(RLIMIT_FSIZE, &cap);
  });
  EXPECT_EQ(failed.exit_code, 2) << failed.err;
  EXPECT_THAT(failed.err, HasSubstr("--out = " + dir.string()));
  EXPECT_THAT(failed.err, HasSubstr("cannot append to " + (dir / "trials.jsonl").string() + ": File too large"));
  EXPECT_EQ(failed.out, "");
  EXPECT_LE(fs::file_size(dir / "trials.jsonl"), limit);
  EXPECT_EQ(read_file(dir / "config.json"), read_file(scratch_ / "study" / "config.json"));

  const CliRun resumed = run_cli("experiment " + smoke() + " --out " + dir.string() + " --threads 2 --quiet --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(record_set(dir), record_set(scratch_ / "study"));
  const std::string text = read_file(dir / "trials.jsonl");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 12);
}

// A closed pipe on stdout (`aags ... | head -c0`) is a write error with exit 2, not death by
// SIGPIPE (exit >= 128).
TEST_F(CliValidation, AClosedStdoutPipeIsReportedNotASignal) {
  const CliRun r = run_cli_argv({"simulate", "--env", "grid_world", "--json"}, [] {
    int ends[2];
    if (pipe(ends) != 0) _exit(126);
    close(ends[0]);
    dup2(ends[1], 1);
    close(ends[1]);
  });
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("cannot write to standard output: Broken pipe"));
}

TEST(Files, LineAndColumnOfAByteOffset) {
  using aags::experiment::line_column;
  EXPECT_EQ(line_column("abc", 1), "line 1, column 1");
  EXPECT_EQ(line_column("abc\ndef", 4), "line 1, column 4");  // the newline ends line 1
  EXPECT_EQ(line_column("abc\ndef", 5), "line 2, column 1");
  EXPECT_EQ(line_column("abc\ndef", 7), "line 2, column 3");
  EXPECT_EQ(line_column("a\n\nb", 4), "line 3, column 1");
  EXPECT_EQ(line_column("ab", 3), "line 1, column 3");  // end of input
}

TEST(Files, WriteFileAtomicallyKeepsTheOldContentOnFailure) {
  const fs::path dir = fs::temp_directory_path() / ("aags_files_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path path = dir / "out.txt";
  aags::experiment::write_file_atomically("--out", path, "first\n");
  EXPECT_EQ(read_file(path), "first\n");
  aags::experiment::write_file_atomically("--out", path, "second\n");
  EXPECT_EQ(read_file(path), "second\n");
  // A link is written through and stays a link.
  fs::create_symlink(path, dir / "link.txt");
  aags::experiment::write_file_atomically("--out", dir / "link.txt", "third\n");
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  EXPECT_EQ(read_file(path), "third\n");
  // No space: the error names the field and the path; no temporary file is left.
  fs::create_symlink("/dev/full", dir / "full");
  EXPECT_THROW(aags::experiment::write_file_atomically("--out", dir / "full", "x"), aags::IoError);
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  try {
    aags::experiment::write_file_atomically("--out", dir / "out.txt" / "sub", "x");
    ADD_FAILURE() << "writing under a regular file succeeded";
  } catch (const aags::IoError& error) {
    EXPECT_THAT(error.what(), HasSubstr("--out = " + (dir / "out.txt" / "sub").string()));
    EXPECT_THAT(error.what(), HasSubstr("Not a directory"));
  }
  EXPECT_EQ(read_file(path), "third\n");
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"out.txt", "link.txt", "full"}));
  fs::remove_all(dir);
}

TEST(Files, ReadTextFileRefusesFilesLargerThanTheCap) {
  try {
    aags::experiment::read_text_file("CONFIG", "/dev/zero", 1 << 20);
    ADD_FAILURE() << "read /dev/zero to the end";
  } catch (const aags::InvalidArgument& error) {
    EXPECT_THAT(error.what(), HasSubstr("CONFIG = /dev/zero"));
    EXPECT_THAT(error.what(), HasSubstr("larger than 1048576 bytes"));
  }
}

}  // namespace
