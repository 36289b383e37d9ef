#pragma once
// The subcommands of the `aags` tool; each lives in apps/<name>_command.cpp and adds itself
// to the application. Errors a user can cause are thrown as aags::InvalidArgument and
// reported by main() as one line on stderr with exit code 2.

#include <filesystem>

#include <CLI/CLI.hpp>

namespace aags::cli {

// The whole command line: parses argv, runs the subcommand, returns the exit code (apps/cli.cpp
// lists them). `self` is the program that runs `aags` again (aags submit's job scripts); empty:
// /proc/self/exe.
int run(int argc, char** argv, const std::filesystem::path& self = {});
// The program given to run(), or /proc/self/exe.
std::filesystem::path self_executable();

// Thrown (by build/aags's provider of "python:" models, apps/main.cpp) when a study names a
// Python model: run() passes it on, and main() hands the whole command line to the Python
// package's aags, which runs Python models.
struct PythonModelRequested {};

void add_belief_command(CLI::App& app);
void add_confidence_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_experiment_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_merge_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_plan_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_submit_command(CLI::App& app);
void add_params_command(CLI::App& app);  // hidden (maintainers): aags params --update / --check
void add_inspect_command(CLI::App& app);
void add_solve_command(CLI::App& app);

}  // namespace aags::cli
