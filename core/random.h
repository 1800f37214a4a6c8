// Seeded random numbers for every layer: the SplitMix64 mixer, the seed derivations built on it, and one set of
// distributions over a 64-bit engine. Every distribution is computed from raw 64-bit outputs (never
// std::uniform_*_distribution, whose values differ between standard libraries), so a seed gives the same numbers
// with any compiler.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace sfa::core {

inline constexpr uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;  // 2^64 / golden ratio, SplitMix64's increment

// SplitMix64's output function (Steele, Lea & Flood 2014): a bijective mix of all 64 bits.
inline uint64_t splitmix64_mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The SplitMix64 generator: state advanced by the golden gamma, output mixed.
class SplitMix64 {
 public:
  using result_type = uint64_t;
  explicit SplitMix64(uint64_t seed = 0) : state_(seed) {}
  uint64_t operator()() { return splitmix64_mix(state_ += kGoldenGamma); }

 private:
  uint64_t state_;
};

// Independent stream `stream` of `seed` (episode planning, cameras, noise, ... in datagen).
inline uint64_t derive_seed(uint64_t seed, uint64_t stream) {
  return splitmix64_mix((splitmix64_mix(seed + kGoldenGamma) ^ stream) + kGoldenGamma);
}

// Seed of the stream (seed, a, b, c), e.g. (run seed, purpose, epoch, sample) in training: each value is
// hash-combined in (boost::hash_combine's step) and the result re-mixed.
inline uint64_t combine_seed(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0) {
  uint64_t x = seed;
  for (uint64_t v : {a, b, c}) {
    x ^= v + kGoldenGamma + (x << 6) + (x >> 2);
    x = splitmix64_mix(x + kGoldenGamma);
  }
  return x;
}

// Seed for item `seed` of a named family (e.g. procedural category "Safe"): the name is hashed in (FNV-1a), so
// Microwave 5 and Safe 5 draw different sequences.
inline uint64_t named_seed(const std::string& name, uint64_t seed) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (unsigned char c : name) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return splitmix64_mix(h ^ (seed + kGoldenGamma));
}

// Distributions over `Engine` (any generator of uniform 64-bit words).
template <class Engine>
class BasicRng {
 public:
  explicit BasicRng(uint64_t seed = 0) : engine_(seed) {}
  uint64_t next_u64() { return engine_(); }
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }  // [0, 1), 53 random bits
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }     // [lo, hi)
  double normal() {                                                               // Box–Muller
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  // [0, n) by one modulo: the bias (n / 2^64) is far below anything a shuffle or a pick can show.
  int64_t randint(int64_t n) { return n <= 0 ? 0 : static_cast<int64_t>(next_u64() % static_cast<uint64_t>(n)); }
  // [lo, hi], both inclusive, exactly uniform (rejection of the low residues).
  int uniform_int(int lo, int hi) {
    if (hi < lo) throw std::invalid_argument("Rng::uniform_int: empty range");
    const uint64_t n = static_cast<uint64_t>(static_cast<int64_t>(hi) - static_cast<int64_t>(lo)) + 1;
    const uint64_t reject_below = (0 - n) % n;
    uint64_t x = next_u64();
    while (x < reject_below) x = next_u64();
    return static_cast<int>(static_cast<int64_t>(lo) + static_cast<int64_t>(x % n));
  }
  bool chance(double p) { return uniform() < p; }
  double sign() { return chance(0.5) ? 1.0 : -1.0; }
  template <class T>
  const T& pick(const std::vector<T>& items) {
    return items.at(static_cast<size_t>(uniform_int(0, static_cast<int>(items.size()) - 1)));
  }

 private:
  Engine engine_;
};

// The generator of nn/ (weights, dropout) and train/ (shuffles, augmentation).
using Rng = BasicRng<SplitMix64>;
// The procedural object generator's and the episode planner's: std::mt19937_64, whose sequence the standard
// fixes, so every object seed keeps the object it has always named (the train / val / test splits are object
// seeds) and every episode seed its moves.
using Mt19937Rng = BasicRng<std::mt19937_64>;

}  // namespace sfa::core
