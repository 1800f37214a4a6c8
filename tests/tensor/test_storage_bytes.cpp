// The storage byte counter (tensor/storage_bytes.h) and the large-buffer cache behind Storage (tensor.cpp): live
// bytes return to their baseline, the peak is the most held at once, buffers of slightly different sizes reuse
// one cached buffer (a sparse net's sizes change every step), and large buffers never come from malloc's heap.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tensor/storage_bytes.h"
#include "tensor/tensor.h"

using namespace sfa;

TEST(StorageBytes, LiveAndPeak) {
  const int64_t base = storage_bytes().live;
  reset_storage_peak();
  {
    Tensor a = Tensor::zeros({1000});         // 4000 bytes
    Tensor b = Tensor::zeros({10}, DType::F64);  // 80 bytes
    EXPECT_EQ(storage_bytes().live, base + 4080);
    Tensor v = reshape(a, {10, 100});  // a view: no new storage
    EXPECT_EQ(storage_bytes().live, base + 4080);
  }
  EXPECT_EQ(storage_bytes().live, base);
  EXPECT_EQ(storage_bytes().peak, base + 4080);
  reset_storage_peak();
  EXPECT_EQ(storage_bytes().peak, base);
}

TEST(StorageBytes, BackwardGivesBackTheGraph) {
  Tensor w = Tensor::full({64, 64}, 0.5).set_requires_grad();
  Tensor x = Tensor::full({32, 64}, 1.0);
  auto step = [&] {
    Tensor loss = sum(relu(matmul(x, w)) * 2.0);
    loss.backward();
  };
  step();  // allocates w's gradient
  const int64_t after_first = storage_bytes().live;
  for (int i = 0; i < 3; ++i) step();
  EXPECT_EQ(storage_bytes().live, after_first);
}

// Sizes between 1 MiB and 1.125 MiB share one size class: 40 of them, each freed before the next, leave one
// buffer in the cache (exact-size keys kept one per distinct size).
TEST(StorageBytes, SlightlyDifferentSizesReuseOneCachedBuffer) {
  std::mt19937 g(5);
  std::uniform_int_distribution<int64_t> floats((1 << 20) / 4 + 1, (9 << 17) / 4);
  { Tensor warm = Tensor::empty({floats(g)}); }
  const int64_t cached = storage_bytes().cached;
  for (int i = 0; i < 40; ++i) {
    Tensor t = Tensor::empty({floats(g)});
    t.data<float>()[t.numel() - 1] = 1.0f;  // the whole size is usable
  }
  EXPECT_EQ(storage_bytes().cached, cached);
}

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)  // under ASan they come from its malloc, to be checked
// Large buffers are mapped directly: their holes can never fragment malloc's heap.
TEST(StorageBytes, LargeBuffersBypassMalloc) {
  const struct mallinfo2 before = mallinfo2();
  {
    Tensor big = Tensor::empty({3 << 20});  // 12 MiB
    const struct mallinfo2 during = mallinfo2();
    EXPECT_LT(during.uordblks + during.hblkhd, before.uordblks + before.hblkhd + (size_t(1) << 20));
  }
}
#endif
