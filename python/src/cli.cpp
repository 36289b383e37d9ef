// The command line in the extension: aags._aags._cli_main runs aags::cli::run, the very code
// of build/aags (apps/cli.cpp), for the package's `aags` command (python/aags/_cli.py) and
// `python -m aags`. Here the provider of Python models is registered (study_models.cpp), so
// a study of "env": "python:MODULE:FACTORY" runs in this process and its workers.
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "../../apps/commands.hpp"
#include "bindings.hpp"

namespace aags::python {

void bind_cli(py::module_& m) {
  m.def(
      "_cli_main",
      [](std::vector<std::string> argv, const std::string& self) {
        std::vector<char*> args;
        for (std::string& word : argv) args.push_back(word.data());
        args.push_back(nullptr);
        const py::gil_scoped_release release;  // a study takes the GIL where it calls the model
        return cli::run(static_cast<int>(argv.size()), args.data(), self);
      },
      py::arg("argv"), py::arg("self") = std::string(),
      "Runs the aags command line with argv (argv[0] the program name) and returns its exit code; `self` is the "
      "program the job scripts of aags submit run.");
}

}  // namespace aags::python
