// AagsConfig: what its table (aags_config.hpp) does not say.
#include "aags/planners/aags_config.hpp"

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
  return rules;
}

}  // namespace aags
