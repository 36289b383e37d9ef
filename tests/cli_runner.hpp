#pragma once
// Runs the built `aags` binary (AAGS_CLI_PATH, defined by tests/CMakeLists.txt) the way a
// user would, for the command-line tests: its exit code, stdout and stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace aags::testing_cli {

struct CliRun {
  int exit_code;
  std::string out;
  std::string err;
};

// `arguments` is passed through the shell. stderr goes to a file of its own (mkstemp), so
// tests of one program running in parallel under ctest -j never share it.
inline CliRun run_cli(const std::string& arguments) {
  std::string err_path = ::testing::TempDir() + "aags_cli_stderr_XXXXXX";
  const int fd = mkstemp(err_path.data());
  if (fd < 0) return {-1, "", "mkstemp failed"};
  close(fd);
  const std::string command = std::string(AAGS_CLI_PATH) + " " + arguments + " 2>" + err_path;
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  const int status = pclose(pipe);
  std::ifstream err_file(err_path);
  std::stringstream err;
  err << err_file.rdbuf();
  std::remove(err_path.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, err.str()};
}

// One JSON value per line of `text`.
inline std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

}  // namespace aags::testing_cli
