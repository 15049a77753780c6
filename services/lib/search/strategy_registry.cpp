#include "search/strategy.h"

namespace bionic::search {

// One line per strategy, each defined in search/strategies/. New strategies go at the end: the
// position of a strategy is part of the study's random streams.
#define BIONIC_REGISTERED_STRATEGIES(X) \
  X(kSbsStrategy)                       \
  X(kPtpStrategy)                       \
  X(kSpiralStrategy)                    \
  X(kWanderStrategy)                    \
  X(kMaxVarianceStrategy)               \
  X(kCoverageStrategy)                  \
  X(kExternalStrategy)

#define BIONIC_DECLARE_STRATEGY(info) extern const StrategyInfo info;
BIONIC_REGISTERED_STRATEGIES(BIONIC_DECLARE_STRATEGY)
#undef BIONIC_DECLARE_STRATEGY

const std::vector<const StrategyInfo*>& Strategies() {
#define BIONIC_LIST_STRATEGY(info) &info,
  static const std::vector<const StrategyInfo*> all = {
      BIONIC_REGISTERED_STRATEGIES(BIONIC_LIST_STRATEGY)};
#undef BIONIC_LIST_STRATEGY
  return all;
}

const StrategyInfo* FindStrategy(const std::string& name) {
  const int index = StrategyIndex(name);
  return index < 0 ? nullptr : Strategies()[static_cast<size_t>(index)];
}

StatusOr<const StrategyInfo*> LookUpStrategy(const std::string& name) {
  if (const StrategyInfo* info = FindStrategy(name)) return info;
  return Status::InvalidArgument("unknown strategy '" + name + "' (" + StrategyNameList() + ")");
}

int StrategyIndex(const std::string& name) {
  const std::vector<const StrategyInfo*>& all = Strategies();
  for (size_t i = 0; i < all.size(); ++i) {
    if (name == all[i]->name) return static_cast<int>(i);
  }
  return -1;
}

std::string StrategyNameList() {
  std::string names;
  for (const StrategyInfo* info : Strategies())
    names += (names.empty() ? "" : ", ") + std::string(info->name);
  return names;
}

}  // namespace bionic::search
