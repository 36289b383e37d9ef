// AagsConfig: what its table (aags_config.hpp) does not say.
#include "aags/planners/aags_config.hpp"

#include <cmath>
#include <limits>

namespace aags {

Dist2BeliefOptions AagsConfig::dist2belief_options() const {
  Dist2BeliefOptions options;
  options.epsilon = epsilon;
  options.k_max = k_max;
  options.method = dist2belief_method_from_name(dist2belief, "dist2belief");
  return options;
}

BeliefRules AagsConfig::belief_rules() const {
  BeliefRules rules;
  rules.outcomes = confidence_outcomes_from_name(confidence_outcomes, "confidence_outcomes");
  rules.mode = belief_mode_from_name(belief, "belief");
  rules.required_confidence = confidence;
  rules.released_frame = released_frame;
  rules.released_intervals = released_intervals;
  rules.idm_strength = idm_strength;
  return rules;
}

double AagsConfig::released_known_threshold() const {
  const double ell = std::log(1.0 / ((2.0 / 3.0) * (1.0 - epsilon)) + 0.5);
  const double sigma = (2.0 / 3.0) * (confidence + 0.5);  // the logistic's value at the threshold
  if (sigma >= 1.0 || ell <= 0.0) return std::numeric_limits<double>::infinity();
  return -std::log(1.0 / sigma - 1.0) / (epsilon * ell * ell);
}

}  // namespace aags
