#include "dds/strategy_field.h"

namespace bionic::dds {
namespace {

// The strategies the legacy enum numbered, in its order. Frozen: a new strategy is named only.
constexpr const char* kLegacyNames[] = {"sbs", "ptp", "spiral", "wander"};
constexpr int kLegacyCount = sizeof kLegacyNames / sizeof kLegacyNames[0];

std::string Read(const std::string& name, msg::LegacyStrategy legacy) {
  if (!name.empty()) return name;
  const int index = static_cast<int>(legacy);
  return index >= 0 && index < kLegacyCount ? kLegacyNames[index] : "unknown";
}

msg::LegacyStrategy LegacyOf(const std::string& name) {
  for (int i = 0; i < kLegacyCount; ++i) {
    if (name == kLegacyNames[i]) return static_cast<msg::LegacyStrategy>(i);
  }
  return msg::LEGACY_STRATEGY_NAMED;
}

}  // namespace

std::string StrategyOf(const msg::SessionConfig& config) {
  return Read(config.strategy(), config.legacy_strategy());
}

std::string StrategyOf(const msg::GoalAssignment& goal) {
  return Read(goal.strategy(), goal.legacy_strategy());
}

void SetStrategy(const std::string& name, msg::SessionConfig* config) {
  config->strategy(name);
  config->legacy_strategy(LegacyOf(name));
}

void SetStrategy(const std::string& name, msg::GoalAssignment* goal) {
  goal->strategy(name);
  goal->legacy_strategy(LegacyOf(name));
}

}  // namespace bionic::dds
