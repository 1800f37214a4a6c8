// core/image.h, core/bitmap_font.h and core/voxel_grid.h on hand-computed cases.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#include <stb_image.h>

#include "core/bitmap_font.h"
#include "core/image.h"
#include "core/voxel_grid.h"

namespace sfa::core {
namespace {

TEST(Image, SetClipsPasteCutsAndPngRoundTrips) {
  Image img(4, 3, Rgb8{10, 20, 30});
  img.set(1, 2, Eigen::Vector3f(1.0f, 0.5f, -1.0f));  // 0.5 * 255 = 127.5 rounds to 128; -1 clamps to 0
  EXPECT_EQ(img.get(1, 2), (Rgb8{255, 128, 0}));
  img.set(4, 0, Rgb8{1, 1, 1});   // outside: ignored
  img.set(-1, 0, Rgb8{1, 1, 1});
  EXPECT_EQ(img.get(3, 0), (Rgb8{10, 20, 30}));
  Image tile(2, 2, Rgb8{200, 0, 0});
  img.paste(tile, 3, 2);  // only (3, 2) lands inside
  EXPECT_EQ(img.get(3, 2), (Rgb8{200, 0, 0}));
  EXPECT_EQ(img.get(2, 2), (Rgb8{10, 20, 30}));
  EXPECT_NEAR(img.colour(1, 2)[1], 128.0f / 255.0f, 1e-7);
  EXPECT_THROW(Image(0, 3), std::invalid_argument);

  const auto path = std::filesystem::temp_directory_path() / ("sfa_core_img_" + std::to_string(getpid()) + ".png");
  write_png(path, img);
  int w = 0, h = 0, c = 0;
  unsigned char* back = stbi_load(path.string().c_str(), &w, &h, &c, 3);
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(w, 4);
  EXPECT_EQ(h, 3);
  EXPECT_TRUE(std::equal(img.pixels.begin(), img.pixels.end(), back));
  stbi_image_free(back);
  std::filesystem::remove(path);
  EXPECT_THROW(write_png("/nonexistent-dir/x.png", img), std::runtime_error);
}

TEST(BitmapFont, DrawsTheGlyphRowsAtScale) {
  Image img(20, 16, Rgb8{255, 255, 255});
  draw_text(img, 1, 1, "1", Rgb8{0, 0, 0}, 2);
  const auto rows = glyph_rows('1');  // row 0 of '1' = 0x04: only column 2 set
  EXPECT_EQ(rows[0], 0x04);
  for (int col = 0; col < kGlyphWidth; ++col) {
    const bool on = rows[0] & (1 << (kGlyphWidth - 1 - col));
    for (int d = 0; d < 4; ++d)  // the 2x2 square of font pixel (col, 0)
      EXPECT_EQ(img.get(1 + col * 2 + d % 2, 1 + d / 2)[0], on ? 0 : 255) << col;
  }
  EXPECT_EQ(glyph_rows('A'), glyph_rows('a'));  // upper case drawn as lower case
}

TEST(VoxelGrid, CentresIndicesAndLocateFollowSpec) {
  VoxelGrid g;  // [-1.5, 1.5]^3
  g.resolution = 4;  // size 0.75
  EXPECT_FLOAT_EQ(g.voxel_size(), 0.75f);
  EXPECT_EQ(g.num_voxels(), 64);
  EXPECT_EQ(g.linear_index(1, 2, 3), (1 * 4 + 2) * 4 + 3);
  EXPECT_EQ(g.ijk(27), Eigen::Vector3i(1, 2, 3));
  EXPECT_TRUE(g.centre(0, 1, 3).isApprox(Eigen::Vector3f(-1.125f, -0.375f, 1.125f)));
  const auto cd = g.centre_double(0, 1, 3);
  EXPECT_DOUBLE_EQ(cd[0], -1.125);
  EXPECT_DOUBLE_EQ(cd[2], 1.125);
  Eigen::Vector3i ijk;
  ASSERT_TRUE(g.locate(Eigen::Vector3f(-1.5f, 0.0f, 1.49f), ijk));  // min face inside, 0 starts voxel 2
  EXPECT_EQ(ijk, Eigen::Vector3i(0, 2, 3));
  EXPECT_FALSE(g.locate(Eigen::Vector3f(1.5f, 0, 0), ijk));  // max face outside (half-open cells)
  EXPECT_FALSE(g.locate(Eigen::Vector3f(std::nanf(""), 0, 0), ijk));
  VoxelGrid h = g;
  EXPECT_TRUE(h == g);
  h.min[2] = 0;
  EXPECT_FALSE(h == g);
}

}  // namespace
}  // namespace sfa::core
