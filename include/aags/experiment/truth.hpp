#pragma once
// Planning quality against the exact solution (docs/EXPERIMENTS.md "Planning quality: the
// truth suite"): the fields a study record carries on an environment with exact transitions
// (aags::ExplicitModel, aags/model.hpp), computed from aags::solve (aags/solve.hpp) at the
// study's truth discount γ (StudyConfig::gamma, study.hpp), whatever the planners' own γ.
//
//   regret = (Q*(s0, best) - Q*(s0, chosen)) / (V_max - V_min),  V = R/(1-γ) for the model's
//            reward bounds [R_min, R_max]: the first decision's simple regret (Bubeck, Munos &
//            Stoltz 2009; Leurent & Maillard 2020 plot it against the budget) as a share of the
//            widest possible value range, so 0 is an optimal first action and 1 the largest
//            gap any model with these bounds can have. 0 when R_max = R_min (every value equal).
//   score  = (J - J_random) / (V*(s0) - J_random), J = Σ_t γ^t r_t the episode's discounted
//            return from s0 (truncated at the study's steps), J_random the uniform-random
//            policy's value at s0: 1 = the optimal value, 0 = the random policy's. Its mean
//            over trials estimates (V^π(s0) - J_random)/(V* - J_random) for the planner's
//            policy π (J is an unbiased sample of V^π up to the truncation). Null when
//            V* - J_random <= 1e-12·(1 + |V*|): the random policy is optimal, nothing to score.
//
// Solving is done once per distinct (environment, env_config without the trial seed, start
// state, γ) in a process-wide cache shared by all threads: a textbook environment's table
// does not depend on the seed (aags/env/finite_mdp.hpp), only, at most, its start. The
// solution is deterministic, so which thread solves first changes no record.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "aags/model.hpp"
#include "aags/solve.hpp"

namespace aags::experiment {

// The record fields of one job: "regret", "v_star", "q_star" (of the chosen action),
// "random_value" and, when `discounted_return` is given (mode "episodes"),
// "discounted_return" and "score" (null as in the header comment). Throws InvalidArgument if
// `chosen` is not among solution.actions.
nlohmann::json truth_fields(const Solution& solution, RewardBounds bounds, double gamma, Action chosen,
                            std::optional<double> discounted_return);

// The solution stored under `key`, computing it with `compute` the first time (in the calling
// thread; other threads asking for the same key meanwhile wait for it; an exception is
// rethrown to each of them and the key is forgotten, so a later call tries again).
std::shared_ptr<const Solution> cached_solution(const std::string& key, const std::function<Solution()>& compute);

// The number of solutions the cache holds (tests).
std::size_t cached_solution_count();

// The cache key of the truth of a study's environment from its start state.
std::string truth_key(const std::string& env, const nlohmann::json& env_config_without_seed,
                      const nlohmann::json& start_pose, double gamma);

}  // namespace aags::experiment
