// Deterministic random numbers for simulations: the same seed gives the same field, walk and
// study on every machine and standard library (std::normal_distribution is implementation
// defined, so normals are drawn here with the polar method). Use it wherever a result must be
// reproducible from a seed (synthetic fields, simulated agents, study runs, benchmarks).
//
// One Random is one stream; give each independent part of a computation its own, seeded with
// Derive, so that adding a part or running parts in another order leaves the others unchanged:
//
//   Random agent(Random::Derive(study_seed, agent_index));
//   const double step = agent.Uniform();     // [0, 1)
//   const double noise = 0.1 * agent.Normal();
//
// A Random is not thread-safe: a thread that draws numbers owns its own.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace bionic {

// A stream of numbers from a 64-bit Mersenne Twister, whose output the C++ standard fixes.
class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1), in steps of 2^-53 (the top 53 bits of one draw).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform integer in [0, n), for n > 0 (0 gives 0). It scales Uniform(), so it is meant for n
  // far below 2^53 (cells, agents), where the bias is negligible.
  uint64_t Below(uint64_t n) { return static_cast<uint64_t>(Uniform() * static_cast<double>(n)); }
  // Standard normal: mean 0, standard deviation 1. Draws come in pairs; the second of a pair is
  // kept for the next call.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * Uniform() - 1.0;
      v = 2.0 * Uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

  // A seed for a sub-stream, so that (study seed, map index) pairs give independent streams:
  // the SplitMix64 finaliser of seed + golden-ratio × (index + 1). Pure; the same everywhere.
  static uint64_t Derive(uint64_t seed, uint64_t index) {
    uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (index + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace bionic
