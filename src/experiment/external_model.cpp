// The registry of external model providers (include/aags/experiment/external_model.hpp).
#include "aags/experiment/external_model.hpp"

#include <map>
#include <mutex>

namespace aags::experiment {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const ExternalModels>, std::less<>> providers;
};

Registry& registry() {
  static Registry instance;
  return instance;
}

}  // namespace

void register_external_models(const std::string& prefix, std::shared_ptr<const ExternalModels> provider) {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  r.providers[prefix] = std::move(provider);
}

const ExternalModels* external_models_for(std::string_view env) {
  const std::size_t colon = env.find(':');
  if (colon == std::string_view::npos) return nullptr;
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  const auto it = r.providers.find(env.substr(0, colon));
  return it == r.providers.end() ? nullptr : it->second.get();
}

}  // namespace aags::experiment
