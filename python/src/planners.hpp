#pragma once
// The planners' configs by kind, shared by planners.cpp (Python simulators) and
// planners_env.cpp (built-in environments).

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "aags/planners/aags.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"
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
    case PlannerKind::kGbop: return visitor(GbopConfig::from_json(json));
  }
  throw std::logic_error("visit_config: unknown PlannerKind");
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
template <class M>
struct PlannerOf<GbopConfig, M> {
  using type = GbopPlanner<M>;
};

}  // namespace aags::python
