// The `aags` command-line tool. Each subcommand is in apps/<name>_command.cpp.
#include <iostream>

#include <CLI/CLI.hpp>

#include "aags/error.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"aags: ambiguity-aware online planning (AAGS, GBOP, UCT)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "aags 0.1.0");
  aags::cli::add_belief_command(app);
  aags::cli::add_confidence_command(app);
  aags::cli::add_calibrate_command(app);
  aags::cli::add_experiment_command(app);
  aags::cli::add_report_command(app);
  aags::cli::add_merge_command(app);
  aags::cli::add_simulate_command(app);
  aags::cli::add_plan_command(app);
  aags::cli::add_run_command(app);
  // Further subcommands register here.

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "aags: error: " << e.what() << " (see aags --help)\n";
    return 2;
  } catch (const aags::InvalidArgument& e) {
    std::cerr << "aags: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "aags: internal error: " << e.what() << '\n';
    return 3;
  }
  return 0;
}
