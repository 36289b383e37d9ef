// The `aags` command-line tool (aags::cli::run, commands.hpp): build/aags's main() and the
// Python package's `aags` command (python/aags/_cli.py) both run it. Each subcommand is in
// apps/<name>_command.cpp.
// Exit codes: 0 success; 2 a user error (a bad argument or config, an unreadable input, an
// unwritable output, a full disk, standard output that cannot be written), one line
// "aags: error: ..." on stderr; 3 an internal error; 130 interrupted by Ctrl-C after writing
// what is consistent (apps/interrupt.hpp). Never killed by SIGPIPE (a closed pipe
// on stdout is reported as a write error).
#include <unistd.h>

#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "aags/error.hpp"
#include "aags/version.hpp"
#include "commands.hpp"
#include "interrupt.hpp"

namespace {

// The output is only good once it has reached standard output (e.g. not /dev/full): 0, or
// 2 with a message when it could not be written.
int finish_output() {
  errno = 0;
  std::cout.flush();  // flushes stdout's buffer too (cout is synchronised with stdio)
  int flush_error = std::cout ? 0 : errno;
  if (std::fflush(stdout) != 0) flush_error = errno;
  if (flush_error == 0 && (std::ferror(stdout) || !std::cout)) {
    // An earlier write failed and its errno is gone: one more byte on the broken output
    // tells why (EPIPE, ENOSPC, ...).
    if (::write(STDOUT_FILENO, "\n", 1) < 0) flush_error = errno;
  }
  if (flush_error != 0 || std::ferror(stdout) || !std::cout) {
    std::cerr << "aags: error: cannot write to standard output"
              << (flush_error != 0 ? std::string(": ") + std::strerror(flush_error) : std::string()) << '\n';
    return 2;
  }
  return 0;
}

// CLI11 answers an unknown first word with "A subcommand is required", which does not name
// the word: this names it and suggests the nearest subcommand.
void check_subcommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return;
  std::vector<std::string> names;  // the listed ones (hidden subcommands have no group)
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->get_name() == argv[1]) return;
    if (!sub->get_group().empty()) names.push_back(sub->get_name());
  }
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
  const std::vector<std::string_view> views(names.begin(), names.end());
  aags::throw_invalid("subcommand", argv[1], "expected one of " + list + aags::did_you_mean(argv[1], views));
}

}  // namespace

namespace aags::cli {

std::filesystem::path& self_executable_slot() {
  static std::filesystem::path path;
  return path;
}

std::filesystem::path self_executable() {
  const std::filesystem::path& path = self_executable_slot();
  return path.empty() ? std::filesystem::read_symlink("/proc/self/exe") : path;
}

int run(int argc, char** argv, const std::filesystem::path& self) {
  self_executable_slot() = self;
  CLI::App app{"aags: ambiguity-aware online planning (AAGS, GBOP, UCT)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("aags ") + aags::kVersion);
  aags::cli::add_belief_command(app);
  aags::cli::add_confidence_command(app);
  aags::cli::add_calibrate_command(app);
  aags::cli::add_experiment_command(app);
  aags::cli::add_report_command(app);
  aags::cli::add_merge_command(app);
  aags::cli::add_simulate_command(app);
  aags::cli::add_plan_command(app);
  aags::cli::add_run_command(app);
  aags::cli::add_submit_command(app);
  aags::cli::add_params_command(app);  // hidden: regenerates the parameter docs
  aags::cli::add_inspect_command(app);
  aags::cli::add_solve_command(app);
  // Further subcommands register here.

  std::signal(SIGPIPE, SIG_IGN);
  try {
    check_subcommand(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    app.exit(e);
    return finish_output();
  } catch (const CLI::CallForAllHelp& e) {
    app.exit(e);
    return finish_output();
  } catch (const CLI::CallForVersion& e) {
    app.exit(e);
    return finish_output();
  } catch (const aags::cli::Interrupted&) {
    // Ctrl-C: what the command wrote is complete (apps/interrupt.hpp).
    const int output = finish_output();
    return output != 0 ? output : aags::cli::kInterruptedExitCode;
  } catch (const CLI::ParseError& e) {
    std::cerr << "aags: error: " << e.what() << " (see aags --help)\n";
    return 2;
  } catch (const aags::InvalidArgument& e) {
    std::cerr << "aags: error: " << e.what() << '\n';
    return 2;
  } catch (const aags::ModelError& e) {
    std::cerr << "aags: error: " << e.what() << '\n';  // a user's model failed (with its traceback)
    return 2;
  } catch (const aags::cli::PythonModelRequested&) {
    throw;  // build/aags hands the command to the Python package (apps/main.cpp)
  } catch (const aags::IoError& e) {
    std::cerr << "aags: error: " << e.what() << '\n';  // a full disk, an unwritable output
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "aags: error: " << e.what() << '\n';  // a path the user gave
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "aags: error: out of memory\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "aags: internal error: " << e.what() << '\n';
    return 3;
  } catch (...) {
    std::cerr << "aags: internal error: unknown exception\n";
    return 3;
  }
  return finish_output();
}

}  // namespace aags::cli
