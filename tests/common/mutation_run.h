// The loop every mutation test of a text reader shares: `cases` seeded mutations of `original`, each handed to
// `parse`, which must return or throw a std::runtime_error / std::invalid_argument; any other exception fails.
#pragma once
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>

#include "tests/common/mutate.h"

namespace sfa::testing {

struct MutationOutcome {
  int parsed = 0, refused = 0;
};

template <class Parse>
MutationOutcome run_text_mutations(const std::string& original, int cases, uint64_t seed, Parse&& parse) {
  std::mt19937_64 rng(seed);
  MutationOutcome out;
  for (int i = 0; i < cases; ++i) {
    const Mutation m = mutate(original, rng);
    try {
      parse(m.text);
      ++out.parsed;
    } catch (const std::runtime_error&) {
      ++out.refused;
    } catch (const std::invalid_argument&) {
      ++out.refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << i << " (" << m.description << "): unexpected " << typeid(e).name() << ": "
                    << e.what();
      return out;
    }
  }
  return out;
}

}  // namespace sfa::testing
