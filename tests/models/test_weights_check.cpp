// `sfa weights check`: SHA-256 on the FIPS 180-4 examples, a folder of four small checkpoints described (net,
// preset matched by config, grid, parameter count, checksum), and each kind of bad folder one error naming the file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "models/model_io.h"
#include "models/sha256.h"
#include "models/weights_check.h"

using namespace sfa;
using namespace sfa::models;
namespace fs = std::filesystem;

namespace {

const char* kTinyPreset = R"(grid: {resolution: 8, min: [-1.5, -1.5, -1.5], extent: 3.0}
hold: {point_transformer: {planes: [16, 32], blocks: [1, 1], strides: [1, 4], nsample: [8, 8], share_planes: 8}}
push: {point_transformer: {planes: [16, 32], blocks: [1, 1], strides: [1, 4], nsample: [8, 8], share_planes: 8}}
aggregation: {unet: {widths: [8, 16], norm: batch}}
joint: {unet: {widths: [8, 16], norm: batch}}
)";

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class WeightsCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("sfa_weights_test_" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(weights());
    fs::create_directories(presets());
    write_file(presets() / "tiny.yaml", kTinyPreset);
    preset_ = parse_model_preset(kTinyPreset, "tiny");
    nn::Rng rng(3);
    for (NetKind k : {NetKind::Hold, NetKind::Push, NetKind::Aggregation, NetKind::Joint}) {
      const std::shared_ptr<Net> net = build_model(preset_.get(k), rng);
      int64_t n = 0;
      for (const auto& [name, t] : net->named_parameters()) n += t.numel();
      parameters_.push_back(n);
      save_model(file(k).string(), *net);
    }
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path weights() const { return root_ / "weights"; }
  fs::path presets() const { return root_ / "presets"; }
  fs::path file(NetKind k) const { return weights() / (std::string(net_kind_name(k)) + ".h5"); }
  std::string error_of() const {
    try {
      check_weights(weights().string(), presets().string());
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }

  fs::path root_;
  ModelPreset preset_;
  std::vector<int64_t> parameters_;
};

}  // namespace

TEST(Sha256, FipsExamples) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // 56 bytes: the padding spills into a second block.
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST_F(WeightsCheck, DescribesEveryCheckpoint) {
  const std::vector<CheckpointSummary> rows = check_weights(weights().string(), presets().string());
  ASSERT_EQ(rows.size(), 4u);
  const NetKind kinds[] = {NetKind::Hold, NetKind::Push, NetKind::Aggregation, NetKind::Joint};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(rows[i].kind, kinds[i]);
    EXPECT_EQ(rows[i].preset, "tiny");
    EXPECT_EQ(rows[i].config.grid.resolution, 8);
    EXPECT_EQ(rows[i].parameters, parameters_[i]);
    EXPECT_EQ(rows[i].bytes, static_cast<int64_t>(fs::file_size(file(kinds[i]))));
    EXPECT_EQ(rows[i].sha256, sha256_hex(read_file(file(kinds[i]))));
  }
  EXPECT_NE(format_weights_table(rows).find("joint"), std::string::npos);
  // Without the preset folder the configs match no preset.
  EXPECT_EQ(check_weights(weights().string(), (root_ / "none").string())[0].preset, "custom");
}

TEST_F(WeightsCheck, MissingFile) {
  fs::remove(file(NetKind::Push));
  EXPECT_NE(error_of().find(file(NetKind::Push).string() + ": missing"), std::string::npos) << error_of();
}

TEST_F(WeightsCheck, CorruptFile) {
  write_file(file(NetKind::Aggregation), "not an HDF5 file");
  const std::string e = error_of();
  EXPECT_EQ(e.rfind(file(NetKind::Aggregation).string(), 0), 0u) << e;
}

TEST_F(WeightsCheck, WrongNetKind) {
  fs::copy_file(file(NetKind::Push), file(NetKind::Hold), fs::copy_options::overwrite_existing);
  EXPECT_EQ(error_of(), file(NetKind::Hold).string() + ": holds a push net, expected hold");
}

TEST_F(WeightsCheck, GridDiffersBetweenNets) {
  ModelConfig c = preset_.joint;
  c.grid.extent = 2.0f;
  nn::Rng rng(1);
  save_model(file(NetKind::Joint).string(), *build_model(c, rng));
  const std::string e = error_of();
  EXPECT_EQ(e.rfind(file(NetKind::Joint).string() + ": grid v=8 min=(-1.5,-1.5,-1.5) extent=2 differs", 0), 0u) << e;
}

TEST_F(WeightsCheck, NotAFolder) {
  EXPECT_THROW(check_weights((root_ / "nowhere").string(), ""), std::runtime_error);
}
