// Seeded random mutations of a reader's input, for the mutation tests of every untrusted-input reader (URDF,
// OBJ/MTL, datasets, checkpoints, configs): each case must end in a clean exception or a valid load, never a
// signal or a hang. Mutations: bytes set to random values, truncation, a line deleted or duplicated, and a hostile
// token inserted ("nan", "inf", "1e400", "../", deep nesting, huge integers, ...).
#pragma once
#include <cstdint>
#include <random>
#include <string>

namespace sfa::testing {

enum class MutationKind { SetBytes, Truncate, DeleteLine, DuplicateLine, InsertToken };

struct Mutation {
  MutationKind kind;
  std::string text;         // the mutated input
  std::string description;  // for failure messages: "case 17: inserted 'nan' at byte 120"
};

// One mutation of `original`, drawn with `rng`. `binary`: only byte sets and truncations (line edits and tokens
// make little sense in HDF5); `first_bytes` > 0 confines byte sets to the first bytes (headers, metadata).
Mutation mutate(const std::string& original, std::mt19937_64& rng, bool binary = false, size_t first_bytes = 0);

}  // namespace sfa::testing
