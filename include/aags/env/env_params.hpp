#pragma once
// Table entries (aags/params.hpp) the environments share: the grid size, a cell, a seed.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/env/episode.hpp"
#include "aags/params.hpp"

namespace aags::env_params {

// An array of exactly n integers within int, else "<key> = <value> is invalid: <what>".
std::vector<int> read_ints(std::string_view key, const nlohmann::json& value, std::size_t n, std::string_view what);
// One integer within int, else "<key> = <value> is invalid: <what>".
int read_int(std::string_view key, const nlohmann::json& value, std::string_view what);
// "<key>[0] (x) = ... is invalid: expected an integer in [0, W-1]" (and y) unless inside.
void require_cell(std::string_view key, Cell cell, int width, int height);

// "size": N (an N x N grid) or [W, H], into the members width and height.
template <class C>
params::Entry<C> size_entry(std::string allowed, std::function<void(const C&)> check) {
  return params::custom<C>(
      "size", "Union[int, Sequence[int]]", std::move(allowed), "grid size: N (N × N) or [W, H]",
      [](C& c, const nlohmann::json& v) {
        constexpr std::string_view what = "expected an integer N (an N x N grid) or [W, H]";
        if (v.is_array()) {
          const std::vector<int> wh = read_ints("size", v, 2, what);
          c.width = wh[0];
          c.height = wh[1];
        } else {
          c.width = c.height = read_int("size", v, what);
        }
      },
      [](const C& c) { return nlohmann::json::array({c.width, c.height}); }, std::move(check));
}

// An optional cell [x, y] (null: absent); whether it lies in the grid is a cross-field rule.
template <class C>
params::Entry<C> cell_entry(std::string name, std::optional<Cell> C::*m, std::string doc) {
  return params::custom<C>(
      name, "Optional[Sequence[int]]", "`[x, y]` in the grid, or null", std::move(doc),
      [name, m](C& c, const nlohmann::json& v) {
        if (v.is_null()) {
          c.*m = std::nullopt;
          return;
        }
        const std::vector<int> xy = read_ints(name, v, 2, "expected [x, y] with integer x and y");
        c.*m = Cell{xy[0], xy[1]};
      },
      [m](const C& c) { return (c.*m) ? nlohmann::json::array({(c.*m)->x, (c.*m)->y}) : nlohmann::json(); });
}

}  // namespace aags::env_params
