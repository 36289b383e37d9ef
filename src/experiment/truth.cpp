// Regret and score against the exact solution (include/aags/experiment/truth.hpp).
#include "aags/experiment/truth.hpp"

#include <cmath>
#include <future>
#include <map>
#include <mutex>

#include "aags/error.hpp"

namespace aags::experiment {
using nlohmann::json;

json truth_fields(const Solution& solution, RewardBounds bounds, double gamma, Action chosen,
                  std::optional<double> discounted_return) {
  std::optional<double> q_chosen;
  for (std::size_t a = 0; a < solution.actions.size() && a < solution.q.size(); ++a) {
    if (solution.actions[a] == chosen) q_chosen = solution.q[a];
  }
  if (!q_chosen) {
    throw_invalid("decision.action", chosen, "expected one of the start state's actions of the exact solution");
  }
  // V_max - V_min for values R/(1-γ) (truth.hpp); the gap V* - Q* is >= 0 up to the
  // solver's tolerance, clamped so that an optimal action has regret exactly 0.
  const double range = (bounds.max - bounds.min) / (1.0 - gamma);
  const double gap = std::max(0.0, solution.value - *q_chosen);
  const double tolerance = 1e-9 * (1.0 + std::abs(solution.value));
  const double regret = range > 0.0 && gap > tolerance ? gap / range : 0.0;
  json fields = {{"regret", regret},
                 {"v_star", solution.value},
                 {"q_star", *q_chosen},
                 {"random_value", solution.random_value}};
  if (discounted_return) {
    const double span = solution.value - solution.random_value;
    fields["discounted_return"] = *discounted_return;
    fields["score"] = span > 1e-12 * (1.0 + std::abs(solution.value))
                          ? json((*discounted_return - solution.random_value) / span)
                          : json(nullptr);
  }
  return fields;
}

namespace {

struct Cache {
  std::mutex mutex;
  std::map<std::string, std::shared_future<std::shared_ptr<const Solution>>> solutions;
};

Cache& cache() {
  static Cache instance;
  return instance;
}

}  // namespace

std::shared_ptr<const Solution> cached_solution(const std::string& key, const std::function<Solution()>& compute) {
  Cache& c = cache();
  std::promise<std::shared_ptr<const Solution>> promise;
  std::shared_future<std::shared_ptr<const Solution>> future;
  bool first = false;
  {
    const std::lock_guard guard(c.mutex);
    const auto [it, inserted] = c.solutions.try_emplace(key);
    if (inserted) it->second = promise.get_future().share();
    future = it->second;
    first = inserted;
  }
  if (first) {  // the first asker solves, outside the lock
    try {
      promise.set_value(std::make_shared<const Solution>(compute()));
    } catch (...) {
      promise.set_exception(std::current_exception());
      const std::lock_guard guard(c.mutex);
      c.solutions.erase(key);
    }
  }
  return future.get();
}

std::size_t cached_solution_count() {
  Cache& c = cache();
  const std::lock_guard guard(c.mutex);
  return c.solutions.size();
}

std::string truth_key(const std::string& env, const json& env_config_without_seed, const json& start_pose, double gamma) {
  // nlohmann::json objects dump with sorted keys, so equal configs give equal keys.
  return json::array({env, env_config_without_seed, start_pose, gamma}).dump();
}

}  // namespace aags::experiment
