// Table entries the environments share (aags/env/env_params.hpp).
#include "aags/env/env_params.hpp"

#include <limits>

#include "aags/error.hpp"

namespace aags::env_params {

int read_int(std::string_view key, const nlohmann::json& v, std::string_view what) {
  if (!v.is_number_integer()) throw_invalid(key, v.dump(), what);
  if (v.is_number_unsigned() ? v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max())
                             : (v.get<long long>() < std::numeric_limits<int>::min() ||
                                v.get<long long>() > std::numeric_limits<int>::max())) {
    throw_invalid(key, v.dump(), "expected an integer that fits in 32 bits");
  }
  return static_cast<int>(v.get<long long>());
}

std::vector<int> read_ints(std::string_view key, const nlohmann::json& v, std::size_t n, std::string_view what) {
  if (!v.is_array() || v.size() != n) throw_invalid(key, v.dump(), what);
  std::vector<int> values;
  for (const nlohmann::json& element : v) values.push_back(read_int(key, element, what));
  return values;
}

void require_cell(std::string_view key, Cell c, int width, int height) {
  if (c.x < 0 || c.x >= width) {
    throw_invalid(std::string(key) + "[0] (x)", c.x, "expected an integer in [0, " + std::to_string(width - 1) + "]");
  }
  if (c.y < 0 || c.y >= height) {
    throw_invalid(std::string(key) + "[1] (y)", c.y, "expected an integer in [0, " + std::to_string(height - 1) + "]");
  }
}

}  // namespace aags::env_params
