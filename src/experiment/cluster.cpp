#include "aags/experiment/cluster.hpp"

#include <regex>

#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/experiment/runner.hpp"

namespace aags::experiment {

namespace fs = std::filesystem;

namespace {

// Characters that mean nothing to a POSIX shell anywhere in a word (no expansion, no
// operator, no assignment: '=' and '~' and '%' are left out on purpose).
bool is_plain_shell_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '@' || c == '+' ||
         c == ':' || c == ',' || c == '.' || c == '/' || c == '_' || c == '-';
}

// A value inside a one-line message: JSON string syntax, so a newline stays "\n".
std::string for_message(std::string_view value) {
  return nlohmann::json(std::string(value)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

bool has_control_or_space(std::string_view text) {
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte <= ' ' || byte == 0x7f) return true;
  }
  return false;
}

// A scheduler name or account: non-empty, printable, no spaces.
void check_name(std::string_view flag, const std::string& value) {
  if (value.empty() || has_control_or_space(value)) {
    throw_invalid(flag, for_message(value), "expected a name without spaces or control characters");
  }
}

std::string index_variable(Scheduler scheduler) {
  return scheduler == Scheduler::slurm ? "SLURM_ARRAY_TASK_ID" : "PBS_ARRAY_INDEX";
}

// Options that both the array and the merge get: queue, time, account, memory (PBS puts
// memory into the select statement, see below), then the user's extra arguments.
void add_common_options(const ClusterSubmission& s, std::vector<std::string>& argv) {
  if (s.scheduler == Scheduler::slurm) {
    if (!s.partition.empty()) argv.push_back("--partition=" + s.partition);
    if (!s.time.empty()) argv.push_back("--time=" + s.time);
    if (!s.mem.empty()) argv.push_back("--mem=" + s.mem);
    if (!s.account.empty()) argv.push_back("--account=" + s.account);
  } else {
    if (!s.partition.empty()) argv.insert(argv.end(), {"-q", s.partition});
    if (!s.time.empty()) argv.insert(argv.end(), {"-l", "walltime=" + s.time});
    if (!s.account.empty()) argv.insert(argv.end(), {"-A", s.account});
  }
  argv.insert(argv.end(), s.scheduler_args.begin(), s.scheduler_args.end());
}

std::string pbs_select(const ClusterSubmission& s, int cpus) {
  return "select=1:ncpus=" + std::to_string(cpus) + (s.mem.empty() ? "" : ":mem=" + s.mem);
}

const char* kScriptHeader =
    "#!/bin/bash\n"
    "# Written by `aags submit` (docs/CLUSTER.md). Every value taken from its command line is\n"
    "# shell-quoted; the scheduler options are arguments of the submission, not lines here.\n";

}  // namespace

std::string shell_quote(std::string_view value) {
  if (value.find('\0') != std::string_view::npos) {
    throw InvalidArgument("shell word = (a value holding a NUL byte) is invalid: no shell word or argument can hold one");
  }
  bool plain = !value.empty();
  for (const char c : value) plain = plain && is_plain_shell_char(c);
  if (plain) return std::string(value);
  std::string word = "'";
  for (const char c : value) {
    if (c == '\'') {
      word += "'\\''";
    } else {
      word += c;
    }
  }
  word += '\'';
  return word;
}

std::string shell_command_line(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& word : argv) {
    if (!line.empty()) line += ' ';
    line += shell_quote(word);
  }
  return line;
}

Scheduler parse_scheduler(std::string_view text) {
  if (text == "slurm") return Scheduler::slurm;
  if (text == "pbs") return Scheduler::pbs;
  throw_invalid("--scheduler", text, "expected slurm or pbs" + did_you_mean(text, {"slurm", "pbs"}));
}

std::string scheduler_name(Scheduler scheduler) { return scheduler == Scheduler::slurm ? "slurm" : "pbs"; }

std::string submit_program(Scheduler scheduler) { return scheduler == Scheduler::slurm ? "sbatch" : "qsub"; }

void check_submission(const ClusterSubmission& s) {
  constexpr int kMaxShards = 100000;
  if (s.shards < 1 || s.shards > kMaxShards) {
    throw_invalid("--shards", s.shards, "expected a number of shards in 1.." + std::to_string(kMaxShards));
  }
  if (s.threads < 1 || s.threads > kMaxThreads) {
    throw_invalid("--threads", s.threads, "expected a number of threads per task in 1.." + std::to_string(kMaxThreads));
  }
  if (!s.partition.empty()) check_name("--partition", s.partition);
  if (!s.account.empty()) check_name("--account", s.account);
  // PBS Pro's walltime: HH:MM:SS. Slurm's --time (sbatch(1)): minutes, minutes:seconds,
  // hours:minutes:seconds, days-hours, days-hours:minutes, days-hours:minutes:seconds.
  static const std::regex kPbsTime("[0-9]{1,4}:[0-5][0-9]:[0-5][0-9]");
  static const std::regex kSlurmTime(
      "[0-9]{1,7}(:[0-5]?[0-9])?|[0-9]{1,5}:[0-5]?[0-9]:[0-5]?[0-9]|[0-9]{1,4}-[0-9]{1,2}(:[0-5]?[0-9](:[0-5]?[0-9])?)?");
  static const std::regex kSlurmMemory("[0-9]{1,12}[KMGT]?");
  static const std::regex kPbsMemory("[0-9]{1,12}([kmgt]?b)?");
  if (!s.time.empty()) {
    if (s.scheduler == Scheduler::pbs && !std::regex_match(s.time, kPbsTime)) {
      throw_invalid("--time", for_message(s.time), "expected a PBS walltime HH:MM:SS (e.g. 01:30:00)");
    }
    if (s.scheduler == Scheduler::slurm && !std::regex_match(s.time, kSlurmTime)) {
      throw_invalid("--time", for_message(s.time),
                    "expected a Slurm time limit MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS (e.g. 01:30:00, "
                    "1-00:00:00)");
    }
  }
  if (!s.mem.empty()) {
    const bool slurm = s.scheduler == Scheduler::slurm;
    if (!std::regex_match(s.mem, slurm ? kSlurmMemory : kPbsMemory)) {
      throw_invalid("--mem", for_message(s.mem),
                    slurm ? "expected Slurm's memory per node: megabytes or a number with K, M, G or T (e.g. 4G)"
                          : "expected PBS's memory: bytes or a number with b, kb, mb, gb or tb (e.g. 4gb)");
    }
  }
  for (const std::string& arg : s.scheduler_args) {
    if (arg.size() < 2 || arg[0] != '-') {
      throw_invalid("--sbatch-arg", for_message(arg),
                    "expected one option of " + submit_program(s.scheduler) +
                        " starting with - (write --qos=high, not --qos high: a word of its own would be read as the script)");
    }
  }
  // Slurm reads % in an output file name as a pattern (%A, %a, %j) and a \ turns them off,
  // so an output directory holding either would scatter or merge the tasks' logs.
  const std::string out = s.out_dir.string();
  if (s.scheduler == Scheduler::slurm && out.find_first_of("%\\") != std::string::npos) {
    throw_invalid("--out", for_message(out), "expected a directory whose path holds no % or \\ (Slurm reads them in log file names)");
  }
}

fs::path scheduler_dir(const ClusterSubmission& s) { return s.out_dir / scheduler_name(s.scheduler); }
fs::path array_script_path(const ClusterSubmission& s) { return scheduler_dir(s) / "array.sh"; }
fs::path merge_script_path(const ClusterSubmission& s) { return scheduler_dir(s) / "merge.sh"; }
fs::path logs_dir(const ClusterSubmission& s) { return scheduler_dir(s) / "logs"; }
fs::path shard_dir(const fs::path& out_dir, int shard) { return out_dir / "shards" / std::to_string(shard); }

std::string render_array_script(const ClusterSubmission& s) {
  const std::string variable = index_variable(s.scheduler);
  const bool pbs_single = s.scheduler == Scheduler::pbs && s.shards == 1;  // no -J: a PBS array needs 2 subjobs
  std::string script = kScriptHeader;
  script += "# One task of the study's job array runs one shard; --resume keeps the trials a\n";
  script += "# previous run of the task finished.\n";
  script += "set -euo pipefail\n";
  if (pbs_single) {
    script += "shard=0\n";
  } else {
    script += "shard=\"${" + variable + ":?run this script as a task of a job array (" +
              (s.scheduler == Scheduler::slurm ? "sbatch --array" : "qsub -J") + ")}\"\n";
  }
  script += "exec " + shell_quote(s.aags.string()) + " experiment " + shell_quote(s.config) + " --out " +
            shell_quote(s.out_dir.string()) + "/shards/\"$shard\" --shard \"$shard\"/" + std::to_string(s.shards) +
            " --threads " + std::to_string(s.threads) + " --resume";
  if (s.trials) script += " --trials " + std::to_string(*s.trials);
  script += "\n";
  return script;
}

std::string render_merge_script(const ClusterSubmission& s) {
  const std::string aags = shell_quote(s.aags.string());
  const std::string out = shell_quote(s.out_dir.string());
  std::string script = kScriptHeader;
  script += "# Runs once every task of the array has succeeded: merges the shards into the study\n";
  script += "# directory (config.json, trials.jsonl) and writes its report (summary.csv).\n";
  script += "set -euo pipefail\n";
  script += aags + " merge " + out;
  for (int shard = 0; shard < s.shards; ++shard) script += " \\\n  " + out + "/shards/" + std::to_string(shard);
  script += "\nexec " + aags + " report " + out + " --csv\n";
  return script;
}

std::vector<std::string> array_submit_command(const ClusterSubmission& s) {
  const std::string logs = logs_dir(s).string();
  std::vector<std::string> argv{submit_program(s.scheduler)};
  if (s.scheduler == Scheduler::slurm) {
    argv.insert(argv.end(), {"--parsable", "--job-name=aags-shards", "--array=0-" + std::to_string(s.shards - 1),
                             "--cpus-per-task=" + std::to_string(s.threads), "--chdir=" + s.out_dir.string(),
                             "--output=" + logs + "/shard-%A_%a.log"});
  } else {
    argv.insert(argv.end(), {"-N", "aags-shards"});
    if (s.shards > 1) argv.insert(argv.end(), {"-J", "0-" + std::to_string(s.shards - 1)});
    argv.insert(argv.end(), {"-l", pbs_select(s, s.threads), "-j", "oe", "-o",
                             logs + (s.shards > 1 ? "/shard-^array_index^.log" : "/shard-0.log")});
  }
  add_common_options(s, argv);
  argv.push_back(array_script_path(s).string());
  return argv;
}

std::vector<std::string> merge_submit_command(const ClusterSubmission& s, std::string_view array_job) {
  const std::string logs = logs_dir(s).string();
  std::vector<std::string> argv{submit_program(s.scheduler)};
  if (s.scheduler == Scheduler::slurm) {
    // A failed task leaves the dependency unsatisfiable: the merge is then cancelled
    // instead of waiting forever, and a new `aags submit` starts over.
    argv.insert(argv.end(), {"--parsable", "--job-name=aags-merge", "--dependency=afterok:" + std::string(array_job),
                             "--kill-on-invalid-dep=yes", "--cpus-per-task=1", "--chdir=" + s.out_dir.string(),
                             "--output=" + logs + "/merge-%j.log"});
  } else {
    argv.insert(argv.end(), {"-N", "aags-merge", "-W", "depend=afterok:" + std::string(array_job), "-l",
                             pbs_select(s, 1), "-j", "oe", "-o", logs + "/merge.log"});
  }
  add_common_options(s, argv);
  argv.push_back(merge_script_path(s).string());
  return argv;
}

std::string parse_job_id(Scheduler scheduler, std::string_view output) {
  std::string_view id = output.substr(0, output.find('\n'));
  while (!id.empty() && (id.back() == '\r' || id.back() == ' ')) id.remove_suffix(1);
  if (scheduler == Scheduler::slurm) id = id.substr(0, id.find(';'));
  const bool ok = scheduler == Scheduler::slurm
                      ? !id.empty() && id.find_first_not_of("0123456789") == std::string_view::npos
                      : !id.empty() && !has_control_or_space(id);
  if (!ok) {
    throw_invalid(submit_program(scheduler) + " output", for_message(output.substr(0, 200)),
                  "expected the job id of the submitted job");
  }
  return std::string(id);
}

}  // namespace aags::experiment
