#pragma once
// Running a study on a batch cluster (`aags submit`, docs/CLUSTER.md): the job scripts and
// the submission commands for a Slurm job array (sbatch --array) or its PBS Pro twin
// (qsub -J), one array task per shard, then a merge job that waits for all of them
// (afterok) and runs `aags merge` and `aags report`.
//
// Files, under DIR/<scheduler>/ (DIR/slurm/ or DIR/pbs/):
//   array.sh   one task: `aags experiment CONFIG --out DIR/shards/I --shard I/N --threads T
//              --resume`, I the task's array index; a rerun keeps the finished trials;
//   merge.sh   `aags merge DIR DIR/shards/0 ... DIR/shards/N-1`, then `aags report DIR --csv`;
//   logs/      the scheduler's output files of every task and of the merge.
//
// No value given by the user reaches a shell as anything but quoted text: every one is
// written into a script through shell_quote, and the scheduler options (partition, time,
// memory, account, the free-form extra arguments) are never written into a script (no
// #SBATCH / #PBS lines): they are arguments of the submission command, which is executed
// directly (execve, no shell). shell_command_line shows such a command as quoted text.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace aags::experiment {

// One POSIX shell word that reads back as exactly `value`: unchanged when it is non-empty
// and made only of the characters A-Z a-z 0-9 @ + : , . / _ -, else the whole value in single
// quotes, each ' written as '\'' (close the quote, an escaped quote, reopen). Inside single
// quotes the shell gives no character a meaning ($, `, \, ", newline, ; ... are plain text).
// A NUL byte cannot be part of a shell word or an argument: InvalidArgument.
std::string shell_quote(std::string_view value);

// The words of `argv`, each shell_quote'd, separated by single spaces.
std::string shell_command_line(const std::vector<std::string>& argv);

enum class Scheduler { slurm, pbs };

// "slurm" / "pbs"; anything else is an InvalidArgument naming --scheduler.
Scheduler parse_scheduler(std::string_view text);
std::string scheduler_name(Scheduler scheduler);
// The submission program: "sbatch" / "qsub".
std::string submit_program(Scheduler scheduler);

// Everything `aags submit` puts into the scripts and the submission commands.
struct ClusterSubmission {
  Scheduler scheduler = Scheduler::slurm;
  std::filesystem::path aags;     // absolute path of the aags binary the tasks run
  std::string config;             // absolute path of the study config, or inline JSON
  std::filesystem::path out_dir;  // absolute
  int shards = 1;
  int threads = 1;
  std::optional<int> trials;  // passed to every shard as --trials
  std::string partition;      // empty: the scheduler's default (also time, mem, account)
  std::string time;           // Slurm: any sbatch --time format (MM … D-HH:MM:SS); PBS: HH:MM:SS
  std::string mem;            // Slurm: 4000, 4G ...; PBS: 4gb ...
  std::string account;
  std::vector<std::string> scheduler_args;  // --sbatch-arg: each passed on as it is
};

// Checks the option values of a submission (their own format, not the study): throws
// InvalidArgument naming the flag (--shards, --threads, --partition, --time, --mem,
// --account, --sbatch-arg, --out), the value and what is allowed.
void check_submission(const ClusterSubmission& submission);

std::filesystem::path scheduler_dir(const ClusterSubmission& submission);  // DIR/slurm or DIR/pbs
std::filesystem::path array_script_path(const ClusterSubmission& submission);
std::filesystem::path merge_script_path(const ClusterSubmission& submission);
std::filesystem::path logs_dir(const ClusterSubmission& submission);
std::filesystem::path shard_dir(const std::filesystem::path& out_dir, int shard);  // DIR/shards/I

std::string render_array_script(const ClusterSubmission& submission);
std::string render_merge_script(const ClusterSubmission& submission);

// The argv of the submission of the array and of the merge (program name first). The merge
// depends on `array_job` (afterok: it runs only once every task has succeeded).
std::vector<std::string> array_submit_command(const ClusterSubmission& submission);
std::vector<std::string> merge_submit_command(const ClusterSubmission& submission, std::string_view array_job);

// The job id in the standard output of the submission program: Slurm's `sbatch --parsable`
// prints "ID" or "ID;CLUSTER" (ID digits), PBS's qsub "ID.SERVER" (e.g. 1234[].pbs01).
// Anything else is an InvalidArgument naming the program.
std::string parse_job_id(Scheduler scheduler, std::string_view output);

}  // namespace aags::experiment
