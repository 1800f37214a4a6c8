// Mutation tests of the object readers: seeded random mutations (tests/common/mutate.h) of the hinge fixture's
// URDF, OBJ and MTL files. Every case must load or throw std::runtime_error naming a file; a signal, a hang or
// any other exception fails the test.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "datagen/objects/load_object.h"
#include "object_test_files.h"
#include "tests/common/mutate.h"

namespace sfa::datagen {
namespace {

const std::filesystem::path kFixture = std::filesystem::path(SFA_TEST_DATA) / "objects" / "hinge_fixture";

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Outcome {
  int loaded = 0, refused = 0;
};

// Mutates `file` (relative to the fixture) `cases` times, loading the object after each mutation.
Outcome run_mutations(const std::string& file, int cases, uint64_t seed) {
  testing::TempObjectDir d;
  std::filesystem::copy(kFixture, d.path(),
                        std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing);
  const std::string original = read_file(kFixture / file);
  std::mt19937_64 rng(seed);
  Outcome out;
  for (int i = 0; i < cases; ++i) {
    const sfa::testing::Mutation m = sfa::testing::mutate(original, rng);
    std::ofstream(d.path() / file, std::ios::binary | std::ios::trunc) << m.text;
    try {
      ::testing::internal::CaptureStderr();  // reversed-limit warnings
      const ArticulatedObject obj = load_object(d.path());
      ::testing::internal::GetCapturedStderr();
      ++out.loaded;
      for (const Link& l : obj.links)
        for (const auto& v : l.visual.vertices)
          if (!v.allFinite()) {
            ADD_FAILURE() << "case " << i << " (" << m.description << "): loaded a non-finite vertex";
            return out;
          }
    } catch (const std::runtime_error& e) {
      ::testing::internal::GetCapturedStderr();
      ++out.refused;
      if (std::string(e.what()).find(d.path().string()) == std::string::npos) {
        ADD_FAILURE() << "case " << i << " (" << m.description << "): message does not name a file: " << e.what();
        return out;
      }
    } catch (const std::exception& e) {
      ::testing::internal::GetCapturedStderr();
      ADD_FAILURE() << "case " << i << " (" << m.description << "): unexpected " << typeid(e).name() << ": "
                    << e.what();
      return out;
    }
  }
  return out;
}

TEST(MutationObjects, UrdfMutationsLoadOrFailCleanly) {
  const auto start = std::chrono::steady_clock::now();
  const Outcome o = run_mutations("mobility.urdf", 1200, 14);
  EXPECT_EQ(o.loaded + o.refused, 1200);
  EXPECT_GT(o.refused, 100);  // the mutations do hit the checks
  EXPECT_GT(o.loaded, 50);    // and many edits (comments, whitespace, names) are harmless
  // A hang ends at ctest's per-test timeout; the time is printed, not asserted (it depends on the machine's load).
  std::printf("%s: %.1f s\n", ::testing::UnitTest::GetInstance()->current_test_info()->name(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

TEST(MutationObjects, ObjMutationsLoadOrFailCleanly) {
  const Outcome a = run_mutations("textured_objs/cube.obj", 700, 15);
  const Outcome b = run_mutations("textured_objs/plate.obj", 500, 16);
  EXPECT_EQ(a.loaded + a.refused + b.loaded + b.refused, 1200);
  EXPECT_GT(a.refused + b.refused, 100);
}

TEST(MutationObjects, MtlMutationsLoadOrFailCleanly) {
  const Outcome a = run_mutations("textured_objs/plate.mtl", 600, 17);
  const Outcome b = run_mutations("textured_objs/cube.mtl", 600, 18);
  EXPECT_EQ(a.loaded + a.refused + b.loaded + b.refused, 1200);
  EXPECT_GT(a.refused + b.refused, 50);
}

TEST(MutationObjects, MetaJsonMutationsLoadOrFailCleanly) {
  const Outcome o = run_mutations("meta.json", 400, 19);
  EXPECT_EQ(o.loaded + o.refused, 400);
  EXPECT_GT(o.refused, 50);
}

}  // namespace
}  // namespace sfa::datagen
