// The strategies the paper compares, by the names the registry gives them (search/strategy.h):
// the study's presets, Tables 2–3 and the claims are written in terms of these three.
#pragma once

namespace bionic::study::paper {

inline constexpr const char kSbs[] = "sbs";        // Score-Biased-Search, the paper's algorithm
inline constexpr const char kPtp[] = "ptp";        // point-to-point, its comparison
inline constexpr const char kSpiral[] = "spiral";  // the single-agent spiral baseline

}  // namespace bionic::study::paper
