// build/aags: the command line (aags::cli::run, apps/cli.cpp) as a C++ program that never
// loads Python. A study of a Python model ("env": "python:MODULE:FACTORY",
// include/aags/experiment/external_model.hpp) needs the interpreter, so build/aags hands
// such a command over whole: it replaces itself (execv: same process, same signals and exit
// code) by the Python package's aags, `python -m aags ARGS...`, the same command line
// compiled into the extension with the provider of Python models (python/src/
// study_models.cpp). It does so before anything is written (the config is checked first).
// The interpreter: $AAGS_PYTHON, else the active virtual environment's ($VIRTUAL_ENV), else
// the one the package was built for; the package: this build's (or this installation's)
// directory, put first on PYTHONPATH. The job scripts of `aags submit` run this program again
// ($AAGS_SELF).
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "aags/experiment/external_model.hpp"
#include "aags/experiment/study.hpp"
#include "commands.hpp"

namespace {
namespace fs = std::filesystem;

class HandToPython final : public aags::experiment::ExternalModels {
 public:
  std::optional<int> check(const aags::experiment::StudyConfig&) const override {
    throw aags::cli::PythonModelRequested{};
  }
  nlohmann::json run_job(const aags::experiment::StudyConfig&, int, std::size_t, bool, nlohmann::json*, bool) const override {
    throw aags::cli::PythonModelRequested{};  // not reached: check() comes first
  }
};

int hand_to_python(int argc, char** argv) {
#ifndef AAGS_PYTHON_EXECUTABLE
  (void)argc, (void)argv;
  std::cerr << "aags: error: env = python:... is invalid: this aags was built without its Python package "
               "(AAGS_BUILD_PYTHON=OFF); Python models run in the package's aags command (pip install .)\n";
  return 2;
#else
  const fs::path self = fs::read_symlink("/proc/self/exe");
  std::string python = AAGS_PYTHON_EXECUTABLE;
  if (const char* chosen = std::getenv("AAGS_PYTHON"); chosen && *chosen) {
    python = chosen;
  } else if (const char* venv = std::getenv("VIRTUAL_ENV"); venv && *venv && fs::exists(fs::path(venv) / "bin" / "python")) {
    python = (fs::path(venv) / "bin" / "python").string();
  }
  // This build's package beside this build's binary; an installed binary's in its prefix.
  const fs::path package = self.parent_path() == fs::path(AAGS_BUILD_DIR) ? fs::path(AAGS_BUILD_DIR) / "python"
                                                                         : fs::path(AAGS_PYTHON_INSTALLED_PACKAGE_DIR);
  if (fs::exists(package / "aags" / "__init__.py")) {
    const char* old = std::getenv("PYTHONPATH");
    const std::string path = package.string() + (old && *old ? ":" + std::string(old) : std::string());
    ::setenv("PYTHONPATH", path.c_str(), 1);
  }
  ::setenv("AAGS_SELF", self.c_str(), 1);
  std::vector<std::string> words{python, "-m", "aags"};
  for (int i = 1; i < argc; ++i) words.emplace_back(argv[i]);
  std::vector<char*> args;
  for (std::string& word : words) args.push_back(word.data());
  args.push_back(nullptr);
  ::execvp(python.c_str(), args.data());
  std::cerr << "aags: error: env = python:... is invalid: a Python model needs the Python interpreter " << python
            << ", which cannot be run: " << std::strerror(errno) << " (set AAGS_PYTHON)\n";
  return 2;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  aags::experiment::register_external_models("python", std::make_shared<HandToPython>());
  try {
    return aags::cli::run(argc, argv);
  } catch (const aags::cli::PythonModelRequested&) {
    return hand_to_python(argc, argv);
  }
}
