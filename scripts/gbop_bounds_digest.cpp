// GBOP's decision, root bounds (hex) and a hash of the bits of every node's and edge's bounds,
// on every textbook environment at budgets 10³ and 10⁴ (without reuse_graph, and with it over
// three decisions) and on sailing at 20 000: a change to GBOP that must leave its searches as
// they were (docs/BENCHMARKS.md "Small models") is checked by building this against the code
// before and after and comparing the outputs, e.g. for the previous gbop.hpp and kl_ball.cpp
// of commit OLD (the rest of the tree the same):
//
//   mkdir -p /tmp/old/aags/planners && git show OLD:include/aags/planners/gbop.hpp > /tmp/old/aags/planners/gbop.hpp
//   git show OLD:src/planners/kl_ball.cpp > /tmp/old/kl_ball.cpp
//   g++ -std=gnu++20 -O2 -DNDEBUG -I/tmp/old -Iinclude -c /tmp/old/kl_ball.cpp -o /tmp/old/kl_ball.o
//   g++ -std=gnu++20 -O2 -DNDEBUG -I/tmp/old -Iinclude scripts/gbop_bounds_digest.cpp /tmp/old/kl_ball.o build/libaags.a -o /tmp/digest_old
//   g++ -std=gnu++20 -O2 -DNDEBUG -Iinclude scripts/gbop_bounds_digest.cpp build/libaags.a -o /tmp/digest_new
//   diff <(/tmp/digest_old) <(/tmp/digest_new) && echo identical
//
// (the object file given before the library replaces the library's kl_ball.o). About 40 s of
// CPU each.
#include <bit>
#include <cstdio>
#include "aags/env/sailing.hpp"
#include "aags/env/textbook.hpp"
#include "aags/planners/gbop.hpp"

template <class M>
void dump(const char* env, const M& m, typename M::State start, std::uint64_t budget, int decisions, bool reuse) {
  aags::GbopConfig config;
  config.budget = budget;
  config.reuse_graph = reuse;
  aags::GbopPlanner<M> planner(m, config);
  for (int d = 0; d < decisions; ++d) {
    const aags::Decision dec = planner.plan(start);
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&](double x) { h = (h ^ std::bit_cast<std::uint64_t>(x)) * 1099511628211ull; };
    const auto& g = planner.graph();
    for (aags::NodeId n = 0; n < g.size(); ++n) {
      mix(planner.node_bounds(n).lower);
      mix(planner.node_bounds(n).upper);
    }
    for (aags::EdgeId e = 0; e < g.num_edges(); ++e) {
      mix(planner.edge_bounds(e).lower);
      mix(planner.edge_bounds(e).upper);
    }
    std::printf("%s budget %llu reuse %d decision %d: action %d samples %llu nodes %zu traj %llu sweeps %llu hash %016llx",
                env, (unsigned long long)budget, reuse, d, (int)dec.action, (unsigned long long)dec.samples, dec.nodes,
                (unsigned long long)dec.trajectories, (unsigned long long)planner.statistics().final_sweeps,
                (unsigned long long)h);
    for (const auto& a : dec.actions) std::printf(" [%a %a %llu]", a.lower, a.upper, (unsigned long long)a.count);
    std::printf("\n");
  }
}

int main() {
  const std::pair<const char*, nlohmann::json> envs[] = {
      {"frozenlake", nlohmann::json::object()}, {"gambler", {{"goal", 16}, {"start", 5}}},
      {"gambler", nlohmann::json::object()},    {"riverswim", nlohmann::json::object()},
      {"sixarms", nlohmann::json::object()},    {"cliff", nlohmann::json::object()},
      {"cliff", {{"slip", 0.1}}},               {"corridor", nlohmann::json::object()}};
  for (std::uint64_t budget : {1000u, 10000u}) {
    for (bool reuse : {false, true}) {
      for (const auto& [name, config] : envs) {
        const aags::FiniteMdp env = aags::make_textbook(name, config);
        dump((std::string(name) + config.dump()).c_str(), env, env.initial_state(), budget, reuse ? 3 : 1, reuse);
      }
    }
  }
  aags::SailingConfig sc;
  sc.seed = 2023;
  const aags::Sailing sailing(sc);
  dump("sailing", sailing, sailing.initial_state(), 20000, 1, false);
}
