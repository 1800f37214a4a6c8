#include "datagen/procedural/random.h"

#include <limits>
#include <stdexcept>

namespace sfa::datagen::procedural {

double Rng::uniform() {
  return (double)(bits() >> 11) * 0x1.0p-53;  // top 53 bits -> exactly representable doubles in [0,1)
}

double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

int Rng::uniform_int(int lo, int hi) {
  if (hi < lo) throw std::invalid_argument("Rng::uniform_int: empty range");
  const uint64_t n = (uint64_t)((int64_t)hi - (int64_t)lo) + 1;
  // Values below 2^64 mod n would make the low residues more likely: reject them.
  const uint64_t reject_below = (0 - n) % n;
  uint64_t x = bits();
  while (x < reject_below) x = bits();
  return (int)((int64_t)lo + (int64_t)(x % n));
}

uint64_t object_engine_seed(const std::string& category, uint64_t seed) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (unsigned char c : category) { h ^= c; h *= 1099511628211ull; }
  uint64_t z = h ^ (seed + 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;  // SplitMix64 finaliser
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace sfa::datagen::procedural
