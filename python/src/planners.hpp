#pragma once
// The planners' configs by kind, shared by planners.cpp (Python simulators) and
// planners_env.cpp (built-in environments).

#include <nlohmann/json.hpp>

#include "aags/planners/aags.hpp"
#include "aags/planners/uct.hpp"
#if AAGS_PYTHON_HAVE_GBOP
#include "aags/planners/gbop.hpp"
#endif
#include "bindings.hpp"

namespace aags::python {

// Calls visitor(config) with the config of `kind` read from `json` by the library's own
// from_json (validation and messages as on the command line); the planner type follows
// from the config type through PlannerOf.
template <class Visitor>
auto visit_config(PlannerKind kind, const nlohmann::json& json, Visitor&& visitor) {
  switch (kind) {
    case PlannerKind::kAags: return visitor(AagsConfig::from_json(json));
    case PlannerKind::kUct: return visitor(UctConfig::from_json(json));
    case PlannerKind::kGbop:
#if AAGS_PYTHON_HAVE_GBOP
      return visitor(GbopConfig::from_json(json));
#else
      break;
#endif
  }
  throw py::value_error("GBOP is not available in this build");
}

template <class Config, class M>
struct PlannerOf;
template <class M>
struct PlannerOf<AagsConfig, M> {
  using type = AagsPlanner<M>;
};
template <class M>
struct PlannerOf<UctConfig, M> {
  using type = UctPlanner<M>;
};
#if AAGS_PYTHON_HAVE_GBOP
template <class M>
struct PlannerOf<GbopConfig, M> {
  using type = GbopPlanner<M>;
};
#endif

}  // namespace aags::python
