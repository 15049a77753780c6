// The strategies, defined once: their order is the wire order of the IDL's `enum Strategy`
// (idl/dds/Common.idl; session/session_spec.cpp checks each against it at compile time), and
// their names are what the API, the store, the CLI and the study use. Each user expands
// BIONIC_STRATEGIES with its own X(Constant, IDL_SUFFIX, "name") to get an enum, a name table
// or a check.
#pragma once

#define BIONIC_STRATEGIES(X)                                                               \
  X(Sbs, SBS, "sbs")          /* Score-Biased-Search */                                    \
  X(Ptp, PTP, "ptp")          /* point-to-point: SBS's goal choice, shortest path, goal */ \
                              /* kept until reached */                                     \
  X(Spiral, SPIRAL, "spiral") /* one agent, outward spiral from the centre */              \
  X(Wander, WANDER, "wander") /* uninformed correlated random walk */

namespace bionic {

// The names in wire order.
inline constexpr const char* kStrategyNames[] = {
#define BIONIC_STRATEGY_NAME(constant, idl, name) name,
    BIONIC_STRATEGIES(BIONIC_STRATEGY_NAME)
#undef BIONIC_STRATEGY_NAME
};
inline constexpr int kStrategyCount = sizeof kStrategyNames / sizeof kStrategyNames[0];

// The name of the strategy at wire position `index`, "unknown" outside them.
inline const char* StrategyNameAt(int index) {
  return index >= 0 && index < kStrategyCount ? kStrategyNames[index] : "unknown";
}

}  // namespace bionic
