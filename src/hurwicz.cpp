#include "aags/hurwicz.hpp"

namespace aags {

std::size_t hurwicz_argmax(std::span<const Interval> bounds, double alpha) noexcept {
  std::size_t best = 0;
  double best_value = hurwicz(bounds[0], alpha);
  for (std::size_t i = 1; i < bounds.size(); ++i) {
    const double value = hurwicz(bounds[i], alpha);
    if (value > best_value) {
      best_value = value;
      best = i;
    }
  }
  return best;
}

}  // namespace aags
