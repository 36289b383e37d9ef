// Belief function of the counts 4,3,2,1 and its expectation bounds, through the installed library.
#include <cstdio>
#include <vector>

#include <aags/dist2belief.hpp>

int main() {
  const std::vector<std::uint64_t> counts{4, 3, 2, 1};
  const std::vector<double> values{1, 2, 3, 4};
  aags::Dist2Belief to_belief({.epsilon = 0.2}, aags::ConfidenceModel::from_name("logistic"));
  const aags::Interval bounds = to_belief(counts).expectation(values, 1.0, 4.0);
  std::printf("%.6f %.6f\n", bounds.lower, bounds.upper);
  return bounds.lower <= bounds.upper ? 0 : 1;
}
