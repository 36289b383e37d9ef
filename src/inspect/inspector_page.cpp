// The inspector page and the environments' part of a decision graph (aags/inspect.hpp).
#include <algorithm>
#include <string>
#include <string_view>

#include "aags/error.hpp"
#include "aags/inspect.hpp"

namespace aags {
namespace detail {
std::string_view inspector_page_template();  // src/inspect/inspector.html, embedded by cmake/EmbedText.cmake
}  // namespace detail

namespace inspect {
namespace {

constexpr std::string_view kDataMarker = "<!-- aags:graph-data -->";

nlohmann::ordered_json cell_json(Cell cell) { return nlohmann::ordered_json::array({cell.x, cell.y}); }

// JSON text that is safe inside <script type="application/json">: with <, > and & written as
// \u escapes no string of the graph can close the element ("</script>") or open a comment,
// and JSON.parse reads the escapes back as the characters they stand for.
std::string script_safe_json(const nlohmann::json& graph) {
  const std::string text = graph.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + text.size() / 16);
  for (const char c : text) {
    switch (c) {
      case '<': out += "\\u003c"; break;
      case '>': out += "\\u003e"; break;
      case '&': out += "\\u0026"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

nlohmann::ordered_json environment_view(const Sailing& env) {
  nlohmann::ordered_json vectors = nlohmann::ordered_json::array();
  for (std::size_t h = 0; h < kDirectionDx.size(); ++h) vectors.push_back({kDirectionDx[h], kDirectionDy[h]});
  return {{"name", "sailing"},         {"width", env.config().width}, {"height", env.config().height},
          {"goal", cell_json(env.goal())}, {"reef", "border"},        {"trap", nullptr},
          {"heading_vectors", std::move(vectors)}};
}

nlohmann::ordered_json environment_view(const GridWorld& env, std::string_view name) {
  const auto trap = env.trap();
  return {{"name", name},
          {"width", env.config().width},
          {"height", env.config().height},
          {"goal", cell_json(env.goal())},
          {"reef", "none"},
          {"trap", trap ? cell_json(*trap) : nlohmann::ordered_json(nullptr)},
          {"heading_vectors", nlohmann::ordered_json::array()}};
}

nlohmann::ordered_json environment_view(const FiniteMdp& env) {
  int width = 1;
  int height = 1;
  for (int s = 0; s < env.num_states(); ++s) {
    const Cell p = env.position(FiniteState{s});
    width = std::max(width, p.x + 1);
    height = std::max(height, p.y + 1);
  }
  const Cell goal = env.goal();
  return {{"name", env.name()},
          {"width", width},
          {"height", height},
          {"goal", goal.x >= 0 ? cell_json(goal) : nlohmann::ordered_json(nullptr)},
          {"reef", "none"},
          {"trap", nullptr},
          {"heading_vectors", nlohmann::ordered_json::array()}};
}

std::string inspector_html(const nlohmann::json& graph) {
  const std::string_view page = detail::inspector_page_template();
  const std::size_t at = page.find(kDataMarker);
  if (at == std::string_view::npos) throw std::logic_error("the inspector page template has no data marker");
  std::string html;
  html.reserve(page.size() + 1024);
  html.append(page.substr(0, at));
  html += "<script type=\"application/json\" id=\"aags-graph\">";
  html += script_safe_json(graph);
  html += "</script>";
  html.append(page.substr(at + kDataMarker.size()));
  return html;
}

}  // namespace inspect
}  // namespace aags
