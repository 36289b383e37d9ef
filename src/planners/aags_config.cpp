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

}  // namespace aags
