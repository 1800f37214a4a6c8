// Portable, seed-deterministic random numbers for the procedural object generator.
// std::uniform_*_distribution is implementation-defined (libstdc++ and libc++ give different values), so every
// distribution here is computed from the raw 64-bit output of std::mt19937_64, whose sequence the standard fixes.
#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace sfa::datagen::procedural {

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  uint64_t bits() { return engine_(); }
  double uniform();                           // [0, 1), 53 random bits
  double uniform(double lo, double hi);       // [lo, hi)
  int uniform_int(int lo, int hi);            // [lo, hi], both inclusive, unbiased (rejection)
  bool chance(double p) { return uniform() < p; }
  double sign() { return chance(0.5) ? 1.0 : -1.0; }
  template <class T>
  const T& pick(const std::vector<T>& items) { return items.at((size_t)uniform_int(0, (int)items.size() - 1)); }

 private:
  std::mt19937_64 engine_;
};

// Seed of the engine for object `seed` of `category`: the category name is hashed in (FNV-1a, then SplitMix64
// finalisation) so that e.g. Microwave 5 and Safe 5 do not draw the same number sequence.
uint64_t object_engine_seed(const std::string& category, uint64_t seed);

}  // namespace sfa::datagen::procedural
