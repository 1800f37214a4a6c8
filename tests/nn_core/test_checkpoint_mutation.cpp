// Mutation test of the checkpoint reader: seeded byte sets and truncations of a small checkpoint. Every case
// must be a clean exception, or a load whose tensors, optimizer state and attributes are exactly the original
// ones (the data is Fletcher-32 checksummed, the metadata by the HDF5 1.10 file format).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "nn/checkpoint.h"
#include "nn/linear.h"
#include "tensor/ops.h"
#include "tests/common/mutate.h"

using namespace sfa;
using namespace sfa::nn;
namespace fs = std::filesystem;

namespace {

class Small : public Module {
 public:
  explicit Small(uint64_t seed) {
    Rng rng(seed);
    a = register_module("a", std::make_shared<Linear>(3, 4, true, rng));
    b = register_module("b", std::make_shared<Linear>(4, 2, true, rng));
    steps = register_buffer("steps", Tensor::zeros({}, DType::I64));
  }
  std::shared_ptr<Linear> a, b;
  Tensor steps;
};

// Every byte of every tensor plus the attributes, for exact comparison.
std::string fingerprint(const Module& m, const CheckpointMeta& meta, const Optimizer& opt) {
  std::string s = meta.config + "|" + std::to_string(meta.train_step) + "|" + std::to_string(opt.lr()) + "|";
  auto add = [&](const NamedTensors& ts) {
    for (const auto& [name, t] : ts) {
      s += name + ":";
      dispatch_all(t.dtype(), [&](auto tag) {
        using T = decltype(tag);
        s.append(reinterpret_cast<const char*>(t.data<T>()), t.numel() * sizeof(T));
      });
    }
  };
  add(m.named_parameters());
  add(m.named_buffers());
  add(opt.state());
  return s;
}

}  // namespace

TEST(CheckpointMutation, DamageIsAnErrorOrChangesNothing) {
  const fs::path dir = fs::temp_directory_path() / ("sfa_ckpt_mutation_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string good = (dir / "good.h5").string(), damaged = (dir / "damaged.h5").string();
  Small model(1);
  Adam opt(model.named_parameters(), AdamOptions{1e-3});
  save_checkpoint(good, model, CheckpointMeta{"net: small\nwidth: 4\n", 42}, &opt);
  std::string expected;
  {
    Small m2(2);
    Adam o2(m2.named_parameters(), AdamOptions{5e-2});
    expected = fingerprint(m2, load_checkpoint(good, m2, &o2), o2);
  }
  std::ifstream in(good, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string bytes = buf.str();

  std::mt19937_64 rng(14);
  int refused = 0, loaded = 0;
  const int cases = 1200;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < cases; ++i) {
    const sfa::testing::Mutation m = sfa::testing::mutate(bytes, rng, /*binary=*/true);
    std::ofstream(damaged, std::ios::binary | std::ios::trunc) << m.text;
    Small target(2);
    Adam target_opt(target.named_parameters(), AdamOptions{5e-2});
    try {
      const CheckpointMeta meta = load_checkpoint(damaged, target, &target_opt);
      ++loaded;
      if (fingerprint(target, meta, target_opt) != expected) {
        ADD_FAILURE() << "case " << i << " (" << m.description << ") loaded changed values without an error";
        break;
      }
    } catch (const std::runtime_error& e) {
      ++refused;
      if (std::string(e.what()).find(damaged) == std::string::npos) {
        ADD_FAILURE() << "case " << i << " (" << m.description << "): message does not name the file: " << e.what();
        break;
      }
    } catch (const std::invalid_argument& e) {  // a damaged name or shape: "does not match the model"
      ++refused;
    }
  }
  EXPECT_EQ(refused + loaded, cases);
  EXPECT_GT(refused, cases / 2);
  // A hang ends at ctest's per-test timeout; the time is printed, not asserted (it depends on the machine's load).
  std::printf("%s: %.1f s\n", ::testing::UnitTest::GetInstance()->current_test_info()->name(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  std::printf("checkpoint mutations: %d refused, %d loaded unchanged, of %d\n", refused, loaded, cases);
  fs::remove_all(dir);
}
