// HDF5 checkpoints: bit-exact round trip of parameters, buffers and optimizer state; training resumed from a
// checkpoint continues bit-identically; loading into a model of another config lists every mismatching name;
// truncated, non-HDF5, wrong-version and missing files give clear errors naming the file; writes are atomic.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "nn/checkpoint.h"
#include "nn/linear.h"
#include "nn/loss.h"
#include "tensor/ops.h"
#include "tests/common/helpers.h"

using namespace sfa;
using namespace sfa::nn;
namespace fs = std::filesystem;

namespace {

// A small model whose config (width, with_extra) changes its parameter names and shapes.
class Model : public Module {
 public:
  Model(int64_t width, bool with_extra, uint64_t seed) {
    Rng rng(seed);
    enc = register_module("enc", std::make_shared<MLP>(std::vector<int64_t>{3, width, width}, rng));
    head = register_module("head", std::make_shared<Linear>(width, 2, true, rng));
    if (with_extra) extra = register_module("extra", std::make_shared<Linear>(2, 2, false, rng));
    running_mean = register_buffer("running_mean", Tensor::zeros({width}));
    counter = register_buffer("num_batches", Tensor::zeros({}, DType::I64));
    stats64 = register_buffer("stats64", Tensor::zeros({2, 2}, DType::F64));
  }
  Tensor forward(const Tensor& x) const { return head->forward(relu(enc->forward(x))); }
  std::shared_ptr<MLP> enc;
  std::shared_ptr<Linear> head, extra;
  Tensor running_mean, counter, stats64;
};

class Checkpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("sfa_nn_core_ckpt_" + std::to_string(getpid()));
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string file(const std::string& name) const { return (dir / name).string(); }
  fs::path dir;
};

Tensor batch_x() {
  std::vector<float> v(4 * 3);
  for (size_t i = 0; i < v.size(); ++i) v[i] = std::sin(0.7f * i);
  return Tensor::from_vector(v, {4, 3});
}
Tensor batch_y() { return Tensor::from_vector<float>({0.5f, -1, 0, 2, 1, 1, -0.5f, 0}, {4, 2}); }

void train_step(Model& m, Optimizer& opt) {
  opt.zero_grad();
  mse_loss(m.forward(batch_x()), batch_y()).backward();
  opt.step();
}

template <class T>
std::vector<uint8_t> bytes(const Tensor& t) {
  const T* p = t.data<T>();
  std::vector<uint8_t> out(t.numel() * sizeof(T));
  std::memcpy(out.data(), p, out.size());
  return out;
}
std::vector<uint8_t> raw_bytes(const Tensor& t) {
  return dispatch_all(t.dtype(), [&](auto tag) { return bytes<decltype(tag)>(t); });
}

void expect_bit_identical(const NamedTensors& a, const NamedTensors& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, b[i].first);
    EXPECT_EQ(a[i].second.dtype(), b[i].second.dtype()) << a[i].first;
    EXPECT_EQ(raw_bytes(a[i].second), raw_bytes(b[i].second)) << a[i].first;
  }
}

using sfa::testing::error_of;

}  // namespace

TEST_F(Checkpoint, RoundTripIsBitExact) {
  Model a(5, false, 1);
  a.running_mean.data<float>()[2] = 0.1f;  // values that are not round in binary
  a.counter.data<int64_t>()[0] = 123456789012345;
  a.stats64.data<double>()[3] = 1.0 / 3.0;
  AdamW opt(a.named_parameters(), AdamOptions{0.01, 0.9, 0.999, 1e-8, 0.01});
  train_step(a, opt);
  train_step(a, opt);
  opt.set_lr(0.00731);
  const std::string path = file("a.h5");
  save_checkpoint(path, a, CheckpointMeta{"model: {width: 5}\n", 2}, &opt);
  EXPECT_FALSE(fs::exists(path + ".tmp-" + std::to_string(getpid())));

  Model b(5, false, 99);  // other initial weights
  AdamW opt_b(b.named_parameters(), AdamOptions{});
  const CheckpointMeta meta = load_checkpoint(path, b, &opt_b);
  EXPECT_EQ(meta.config, "model: {width: 5}\n");
  EXPECT_EQ(meta.train_step, 2);
  EXPECT_TRUE(meta.has_optimizer);
  expect_bit_identical(a.named_parameters(), b.named_parameters());
  expect_bit_identical(a.named_buffers(), b.named_buffers());
  expect_bit_identical(opt.state(), opt_b.state());
  EXPECT_EQ(opt_b.lr(), 0.00731);
  // loaded into the existing storage: the members see the values
  EXPECT_EQ(b.counter.data<int64_t>()[0], 123456789012345);
  const CheckpointMeta info = read_checkpoint_meta(path);
  EXPECT_EQ(info.train_step, 2);
}

TEST_F(Checkpoint, ResumedTrainingIsIdentical) {
  Model straight(6, false, 3);
  Adam opt_s(straight.named_parameters(), AdamOptions{0.02});
  for (int i = 0; i < 4; ++i) train_step(straight, opt_s);

  Model first(6, false, 3);
  Adam opt_f(first.named_parameters(), AdamOptions{0.02});
  for (int i = 0; i < 2; ++i) train_step(first, opt_f);
  const std::string path = file("resume.h5");
  save_checkpoint(path, first, CheckpointMeta{"", 2}, &opt_f);

  Model resumed(6, false, 777);
  Adam opt_r(resumed.named_parameters(), AdamOptions{0.02});
  EXPECT_EQ(load_checkpoint(path, resumed, &opt_r).train_step, 2);
  for (int i = 0; i < 2; ++i) train_step(resumed, opt_r);
  expect_bit_identical(straight.named_parameters(), resumed.named_parameters());
  expect_bit_identical(opt_s.state(), opt_r.state());
}

TEST_F(Checkpoint, OtherConfigListsAllMismatches) {
  Model a(5, true, 1);
  const std::string path = file("cfg.h5");
  save_checkpoint(path, a, CheckpointMeta{"width: 5, extra: true"});
  Model b(4, false, 2);  // narrower, and without "extra"
  const auto before = b.head->weight.to_vector<float>();
  const std::string msg = error_of([&] { load_checkpoint(path, b); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  for (const char* name : {"'enc.0.weight'", "'enc.0.bias'", "'enc.1.weight'", "'enc.1.bias'", "'head.weight'",
                           "'running_mean'", "unexpected 'extra.weight'"})
    EXPECT_NE(msg.find(name), std::string::npos) << name << " not in: " << msg;
  EXPECT_NE(msg.find("'enc.0.weight': file has float32 [5, 3], model has float32 [4, 3]"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("'head.bias'"), std::string::npos) << "head.bias matches: " << msg;
  EXPECT_EQ(b.head->weight.to_vector<float>(), before) << "a failed load must leave the model untouched";

  Model c(5, false, 2);  // file lacks nothing but has "extra"; and a model with more than the file:
  Model d(5, true, 2);
  save_checkpoint(path, c, CheckpointMeta{});
  const std::string missing = error_of([&] { load_checkpoint(path, d); });
  EXPECT_NE(missing.find("missing 'extra.weight'"), std::string::npos) << missing;
  // optimizer requested but not saved / of another kind
  SGD sgd(c.named_parameters(), SGDOptions{0.1, 0.9});
  EXPECT_NE(error_of([&] { load_checkpoint(path, c, &sgd); }).find("has no optimizer state"), std::string::npos);
  Adam adam(c.named_parameters(), AdamOptions{});
  save_checkpoint(path, c, CheckpointMeta{}, &adam);
  EXPECT_NE(error_of([&] { load_checkpoint(path, c, &sgd); }).find("optimizer state is for 'adam'"), std::string::npos);
}

TEST_F(Checkpoint, TruncatedAndForeignFilesAreClearErrors) {
  Model a(8, false, 1);
  const std::string good = file("good.h5");
  save_checkpoint(good, a, CheckpointMeta{"x"});
  const auto size = fs::file_size(good);
  for (double keep : {0.5, 0.95}) {
    const std::string cut = file("cut.h5");
    {
      std::ifstream in(good, std::ios::binary);
      std::vector<char> buf(size);
      in.read(buf.data(), (std::streamsize)size);
      std::ofstream out(cut, std::ios::binary | std::ios::trunc);
      out.write(buf.data(), (std::streamsize)(size * keep));
    }
    Model b(8, false, 2);
    const std::string msg = error_of([&] { load_checkpoint(cut, b); });
    EXPECT_NE(msg.find("checkpoint " + cut), std::string::npos) << msg;
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  }
  const std::string text = file("notes.h5");
  std::ofstream(text) << "this is not HDF5\n";
  Model b(8, false, 2);
  const std::string msg = error_of([&] { load_checkpoint(text, b); });
  EXPECT_NE(msg.find(text), std::string::npos) << msg;
  EXPECT_NE(msg.find("not an HDF5 file"), std::string::npos) << msg;
  EXPECT_NE(error_of([&] { load_checkpoint(file("absent.h5"), b); }).find("cannot read the file"), std::string::npos);
}

TEST_F(Checkpoint, CorruptedDataFailsItsChecksum) {
  Model a(8, false, 1);
  float* w = a.enc->layers[1]->weight.data<float>();
  for (int i = 0; i < 64; ++i) w[i] = 1234.5f;  // a pattern to find in the file
  const std::string path = file("flip.h5");
  save_checkpoint(path, a, CheckpointMeta{});
  std::vector<char> buf(fs::file_size(path));
  std::ifstream(path, std::ios::binary).read(buf.data(), (std::streamsize)buf.size());
  const float pattern[4] = {1234.5f, 1234.5f, 1234.5f, 1234.5f};
  auto it = std::search(buf.begin(), buf.end(), (const char*)pattern, (const char*)pattern + sizeof(pattern));
  ASSERT_NE(it, buf.end());
  it[2] ^= 0x10;  // one flipped bit inside enc.1.weight
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(buf.data(), (std::streamsize)buf.size());
  Model b(8, false, 2);
  const std::string msg = error_of([&] { load_checkpoint(path, b); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot read model/enc.1.weight"), std::string::npos) << msg;
}

TEST_F(Checkpoint, WrongVersionAndForeignHdf5) {
  Model a(4, false, 1);
  const std::string path = file("v.h5");
  save_checkpoint(path, a, CheckpointMeta{});
  {  // bump format_version to 2 with the HDF5 API
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    hid_t at = H5Aopen(f, "format_version", H5P_DEFAULT);
    const int64_t v = 2;
    H5Awrite(at, H5T_NATIVE_INT64, &v);
    H5Aclose(at);
    H5Fclose(f);
  }
  const std::string msg = error_of([&] { load_checkpoint(path, a); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("format_version 2, this build reads version 1"), std::string::npos) << msg;
  // an HDF5 file that is not a checkpoint
  const std::string other = file("other.h5");
  H5Fclose(H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  EXPECT_NE(error_of([&] { read_checkpoint_meta(other); }).find("not an sfa checkpoint"), std::string::npos);
}

TEST_F(Checkpoint, FailedWriteLeavesNoFile) {
  Model a(4, false, 1);
  const std::string path = (dir / "no_such_dir" / "x.h5").string();
  const std::string msg = error_of([&] { save_checkpoint(path, a, CheckpointMeta{}); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(path));
  // overwriting an existing checkpoint replaces it whole
  const std::string p2 = file("over.h5");
  save_checkpoint(p2, a, CheckpointMeta{"first"});
  save_checkpoint(p2, a, CheckpointMeta{"second"});
  EXPECT_EQ(read_checkpoint_meta(p2).config, "second");
  for (auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}
