#pragma once
// Runs the built `aags` binary (AAGS_CLI_PATH, defined by tests/CMakeLists.txt) the way a
// user would, for the command-line tests: its exit code, stdout and stderr.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace aags::testing_cli {

// Starts the aags binary with `args` (no shell) in a child process, its stdout and stderr
// written to the files `out_path` and `err_path` (e.g. "/dev/null"); returns the child's pid
// for waitpid / kill.
inline pid_t spawn_cli(const std::vector<std::string>& args, const std::string& out_path,
                       const std::string& err_path) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 1);
    ::dup2(::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 2);
    std::vector<std::string> copy = args;
    std::string program = AAGS_CLI_PATH;
    std::vector<char*> argv = {program.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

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

// Runs the binary with `args` (no shell) in a child process: stdout and stderr go to files
// of their own, then `in_child` runs (e.g. to set a resource limit or replace stdout), then
// the binary is exec'ed. exit_code is -1 when the child was killed by a signal.
template <class InChild>
CliRun run_cli_argv(const std::vector<std::string>& args, InChild in_child) {
  std::string out_path = ::testing::TempDir() + "aags_cli_stdout_XXXXXX";
  std::string err_path = ::testing::TempDir() + "aags_cli_stderr_XXXXXX";
  const int out_fd = mkstemp(out_path.data());
  const int err_fd = mkstemp(err_path.data());
  if (out_fd < 0 || err_fd < 0) return {-1, "", "mkstemp failed"};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out_fd, 1);
    dup2(err_fd, 2);
    in_child();
    std::vector<std::string> copy = args;
    std::string program = AAGS_CLI_PATH;
    std::vector<char*> argv = {program.data()};
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  close(out_fd);
  close(err_fd);
  int status = 0;
  waitpid(pid, &status, 0);
  auto slurp = [](const std::string& path) {
    std::ifstream file(path);
    std::stringstream text;
    text << file.rdbuf();
    std::remove(path.c_str());
    return text.str();
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out_path), slurp(err_path)};
}

// One JSON value per line of `text`.
// A fixture with a fresh scratch directory per test (named by `prefix`, the process and the
// test), removed after it, and a writer of JSON configs into it.
class ScratchTest : public testing::Test {
 protected:
  explicit ScratchTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    scratch_ = std::filesystem::temp_directory_path() /
               (prefix_ + std::to_string(::getpid()) + "_" + testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(scratch_);
    std::filesystem::create_directories(scratch_);
  }
  void TearDown() override { std::filesystem::remove_all(scratch_); }

  std::filesystem::path write_config(const std::string& name, const nlohmann::json& config) {
    const std::filesystem::path path = scratch_ / name;
    std::ofstream(path) << config.dump(2);
    return path;
  }

  std::filesystem::path scratch_;

 private:
  std::string prefix_;
};

// The whole content of a file (empty if it cannot be read).
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

inline std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

}  // namespace aags::testing_cli
