#pragma once
// The subcommands of the `aags` tool; each lives in apps/<name>_command.cpp and adds itself
// to the application. Errors a user can cause are thrown as aags::InvalidArgument and
// reported by main() as one line on stderr with exit code 2.

#include <CLI/CLI.hpp>

namespace aags::cli {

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
