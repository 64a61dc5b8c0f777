#include <gtest/gtest.h>

#include "common/maps/render.hpp"
#include "common/maps/stats.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::maps {
namespace {

using surveyor::testing::map_from_ascii;

TEST(Stats, RectanglesAreConvexAndLShapesConcave) {
  EXPECT_TRUE(outline_convex(testing::empty_room(5, 3)));
  EXPECT_FALSE(outline_convex(map_from_ascii({"      ", " S... ", " .... ", " ..   ", " ..   ", "      "})));
  // Too small an L is digitally convex: the missing cell lies outside the hull of the others.
  EXPECT_TRUE(outline_convex(map_from_ascii({"S..", "...", ".. "})));
  // A digital diamond (every cell whose centre lies in a convex shape) is convex.
  EXPECT_TRUE(outline_convex(map_from_ascii({"   .   ", "  ...  ", " ..S.. ", "  ...  ", "   .   "})));
  // A one-cell notch in the middle of an edge makes it concave.
  EXPECT_FALSE(outline_convex(map_from_ascii({"S. .", "....", "...."})));
}

TEST(Stats, TableShowsMeanAndStdLikeThePaper) {
  MapSet set;
  set.kind = "d1";
  set.seed = 3;
  set.source = "generated";
  set.maps.push_back(map_from_ascii({"S.#.", "...."}));          // 8 cells, 1 wall
  set.maps.push_back(map_from_ascii({"S.#.", "..#.", "...."}));  // 12 cells, 2 walls
  const MapSetStats s = compute_stats(set);
  EXPECT_EQ(s.maps, 2);
  EXPECT_EQ(s.convex, 2);
  EXPECT_DOUBLE_EQ(s.size_mean, 10.0);
  EXPECT_DOUBLE_EQ(s.size_std, 2.0);
  EXPECT_NEAR(s.walls_mean, (1.0 / 8 + 2.0 / 12) / 2, 1e-12);
  const std::string table = format_stats_table(s, "x.maps");
  EXPECT_NE(table.find("| Size | 10 (2) cells |"), std::string::npos) << table;
  EXPECT_NE(table.find("| %Walls | 14.58% (2.08%) |"), std::string::npos) << table;
  EXPECT_NE(table.find("Convex (2 of 2)"), std::string::npos) << table;
  EXPECT_NE(format_stats_json(s, "x.maps").find("\"size_mean\": 10.0"), std::string::npos);
}

TEST(Stats, LargeNumbersGetThousandsSeparators) {
  MapSet set;
  set.maps.push_back(testing::empty_room(60, 62));
  EXPECT_NE(format_stats_table(compute_stats(set), "t").find("3,720 (0) cells"), std::string::npos);
}

TEST(Render, ColoursFollowTheLegendAndScale) {
  const Map map = map_from_ascii({" S#"});
  const RgbImage image = render_map(map, 2);
  ASSERT_EQ(image.width, 6);
  ASSERT_EQ(image.height, 2);
  auto pixel = [&](int x, int y) {
    const auto i = static_cast<std::size_t>(y * image.width + x) * 3;
    return std::array<std::uint8_t, 3>{image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]};
  };
  EXPECT_EQ(pixel(1, 1), kOutsideColour);
  EXPECT_EQ(pixel(2, 0), kStartColour);
  EXPECT_EQ(pixel(5, 1), kWallColour);
  RgbImage painted = image;
  fill_cell(painted, Cell{2, 0}, 2, {255, 0, 0});
  fill_cell(painted, Cell{9, 9}, 2, {255, 0, 0});  // off the image: ignored
  EXPECT_EQ(painted.rgb[static_cast<std::size_t>(4 * 3)], 255);
  EXPECT_THROW((void)render_map(map, 0), std::invalid_argument);
}

TEST(Render, PngWritesAndReadsBack) {
  testing::TempDir dir;
  const RgbImage image = render_map(testing::empty_room(3, 2), 3);
  write_png(image, dir.file("r.png"));
  const RgbImage back = read_rgb_image(dir.file("r.png"));
  EXPECT_EQ(back.width, image.width);
  EXPECT_EQ(back.rgb, image.rgb);
  EXPECT_THROW(write_png(image, dir.file("no/such/dir/r.png")), std::runtime_error);
}

// Fuzz finding image_import/regressions/dicom_header_abort.bin: bytes that OpenCV would route to its DICOM
// reader (which aborts on them) are refused by signature, naming the source; a real PNG still decodes.
TEST(Render, DecodeRefusesFormatsOtherThanPngJpegBmpPnm) {
  std::vector<std::uint8_t> dicom(132, 0);
  dicom[128] = 'D', dicom[129] = 'I', dicom[130] = 'C', dicom[131] = 'M';
  try {
    (void)decode_rgb_image(dicom, "scan.png");
    FAIL() << "a DICOM preamble was decoded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("scan.png: not a PNG, JPEG, BMP or PNM image"), std::string::npos);
  }
  testing::TempDir dir;
  const RgbImage image = render_map(testing::empty_room(3, 2), 3);
  write_png(image, dir.file("r.png"));
  EXPECT_EQ(read_rgb_image(dir.file("r.png")).rgb, image.rgb);
}

}  // namespace
}  // namespace surveyor::maps
