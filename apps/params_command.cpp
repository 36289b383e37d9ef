// `aags params` (hidden; for maintainers): the parameter tables (aags/parameter_catalogue.hpp)
// as JSON, and the generated regions of the .pyi stub and the docs.
//
//   aags params                     every table as JSON
//   aags params --update FILE...    rewrite each generated region of FILEs from the tables
//   aags params --check FILE...     exit 2 naming the first FILE whose regions are stale
//
// A region is the lines between a line holding "BEGIN GENERATED aags params: <what> <table>"
// and the next line holding "END GENERATED" (in any comment syntax). <what> is
//   doc-table      a markdown table: key | default | allowed | meaning
//   doc-grid-table the grid table with both defaults (grid_world, grid_tunnel)
//   pyi-init       the keyword arguments of a planner's or environment's __init__
//   doc-keys       the keyword arguments as a markdown paragraph: `key=default`, ... (docs/PYTHON.md)
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/parameter_catalogue.hpp"
#include "commands.hpp"

namespace aags::cli {
namespace {

using nlohmann::json;

constexpr std::string_view kBegin = "BEGIN GENERATED aags params: ";
constexpr std::string_view kEnd = "END GENERATED";
constexpr std::string_view kRegenerate =
    "build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md";

std::string escape_cell(std::string text) {
  for (std::size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2)) text.replace(at, 1, "\\|");
  return text;
}

std::string doc_table(const json& parameters) {
  std::string out = "| key | default | allowed | meaning |\n|---|---|---|---|\n";
  for (const json& p : parameters) {
    out += "| `" + p["name"].get<std::string>() + "` | `" + p["default"].dump() + "` | " +
           escape_cell(p["allowed"].get<std::string>()) + " | " + escape_cell(p["doc"].get<std::string>()) + " |\n";
  }
  return out;
}

// The grid world and the tunnel share a table; their defaults differ.
std::string doc_grid_table() {
  const json& grid = parameter_table("grid_world").parameters;
  const json& tunnel = parameter_table("grid_tunnel").parameters;
  std::string out = "| key | grid_world default | grid_tunnel default | allowed | meaning |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < grid.size(); ++i) {
    out += "| `" + grid[i]["name"].get<std::string>() + "` | `" + grid[i]["default"].dump() + "` | `" +
           tunnel[i]["default"].dump() + "` | " + escape_cell(grid[i]["allowed"].get<std::string>()) + " | " +
           escape_cell(grid[i]["doc"].get<std::string>()) + " |\n";
  }
  return out;
}

// A JSON value as a Python literal.
std::string python_literal(const json& value) {
  if (value.is_null()) return "None";
  if (value.is_boolean()) return value.get<bool>() ? "True" : "False";
  if (value.is_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < value.size(); ++i) out += (i ? ", " : "") + python_literal(value[i]);
    return out + "]";
  }
  return value.dump();  // numbers and strings read the same in Python
}

// The keyword-only parameters of __init__, one per line with its doc as a comment.
std::string pyi_init(const TableDescription& table) {
  const bool planner = table.kind == "planner";
  std::string out = "    def __init__(\n        self,\n";
  if (planner) out += "        model: Model,\n        config: Optional[dict] = None,\n";
  out += "        *,\n";
  for (const json& p : table.parameters) {
    out += "        " + p["name"].get<std::string>() + ": " + p["type"].get<std::string>() + " = " +
           python_literal(p["default"]) + ",  # " + p["doc"].get<std::string>() + "\n";
  }
  return out + "    ) -> None: ...\n";
}

// Every keyword with its default, `key=default`, wrapped at 92 columns (a paragraph of the
// Python docs; the meanings are in the doc-tables and the stub).
std::string doc_keys(const json& parameters) {
  std::string out;
  std::size_t column = 0;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    std::string item = "`" + parameters[i]["name"].get<std::string>() + "=" + python_literal(parameters[i]["default"]) + "`";
    item += i + 1 < parameters.size() ? "," : ".";
    if (column > 0 && column + 1 + item.size() > 92) {
      out += "\n";
      column = 0;
    } else if (column > 0) {
      out += " ";
      ++column;
    }
    out += item;
    column += item.size();
  }
  return out + "\n";
}

std::string render(const std::string& spec) {
  std::istringstream words(spec);
  std::string what;
  std::string name;
  words >> what >> name;
  if (what == "doc-table") return doc_table(parameter_table(name).parameters);
  if (what == "doc-grid-table") return doc_grid_table();
  if (what == "pyi-init") return pyi_init(parameter_table(name));
  if (what == "doc-keys") return doc_keys(parameter_table(name).parameters);
  throw_invalid("generated region", spec, "expected doc-table <table>, doc-grid-table, pyi-init <table> or doc-keys <table>");
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_invalid("FILE", path, "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The file with every generated region rewritten.
std::string regenerate(const std::string& path, const std::string& text) {
  std::istringstream in(text);
  std::string out;
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (inside) {
      if (line.find(kEnd) == std::string::npos) continue;
      inside = false;
    }
    out += line + "\n";
    if (const auto at = line.find(kBegin); at != std::string::npos) {
      std::string spec = line.substr(at + kBegin.size());
      if (const auto close = spec.find("-->"); close != std::string::npos) spec.resize(close);
      out += render(spec);
      inside = true;
    }
  }
  if (inside) throw_invalid("FILE", path, "a generated region has no \"END GENERATED\" line");
  return out;
}

int run_params(const std::vector<std::string>& update, const std::vector<std::string>& check) {
  if (update.empty() && check.empty()) {
    json all = json::array();
    for (const TableDescription& t : parameter_catalogue()) {
      all.push_back({{"kind", t.kind}, {"name", t.name}, {"parameters", t.parameters}});
    }
    std::cout << all.dump(2) << '\n';
    return 0;
  }
  for (const std::string& path : update) {
    const std::string text = read_text(path);
    const std::string fresh = regenerate(path, text);
    if (fresh == text) continue;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << fresh;
    out.flush();
    if (!out) throw_invalid("FILE", path, "cannot be written");
    std::cout << "updated " << path << '\n';
  }
  for (const std::string& path : check) {
    const std::string text = read_text(path);
    if (regenerate(path, text) != text) {
      throw_invalid("FILE", path, "its generated parameter tables are out of date; regenerate with: " + std::string(kRegenerate));
    }
  }
  return 0;
}

}  // namespace

void add_params_command(CLI::App& app) {
  auto update = std::make_shared<std::vector<std::string>>();
  auto check = std::make_shared<std::vector<std::string>>();
  CLI::App* sub = app.add_subcommand("params", "the parameter tables as JSON; regenerate or check the generated docs");
  sub->group("");  // hidden: for maintainers
  sub->add_option("--update", *update, "rewrite the generated regions of these files");
  sub->add_option("--check", *check, "exit 2 if a generated region of these files is stale");
  sub->callback([update, check] { run_params(*update, *check); });
}

}  // namespace aags::cli
