// `cellwatch explain`: the cause of a stop in words for the three kinds the issue names — pixels
// without a reading (beyond the range), a pseudo-object (Fig. 2's crossing shadows) and a true
// object — and for a blind spot at the robot (a pole in front of its base), on small scenes
// built for each (tests/tools/data/explain_*.yaml), and its pictures: a sensor's image of the
// right size whose highlighted pixels are exactly the segment's (count and pixel box as the
// explanation states them), and the cell's views with the object marked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "sensors/image_io.h"
#include "tests/support/property.h"
#include "tests/support/temp_dir.h"
#include "tests/tools/cellwatch_cli.h"
#include "tests/tools/recording_support.h"

namespace cellwatch {
namespace {

std::string explain(const std::string& scenario, const std::string& extra, int& status) {
  return testing::cellwatch_cli("explain " + testing::source_path("tests/tools/data/" + scenario) + " --frame 0 " + extra,
                                status);
}

bool has(const std::string& out, const std::string& words) { return out.find(words) != std::string::npos; }

TEST(ExplainCommand, NamesAStopByAPseudoObject) {
  int status = 0;
  const std::string out = explain("explain_pseudo.yaml", "", status);
  ASSERT_EQ(status, 0) << out;
  // Two surfaces (the boxes' shadows) intersected, nothing inside.
  EXPECT_TRUE(has(out, "it is cam0's segment ")) << out;
  EXPECT_TRUE(has(out, "intersected with cam1's segment ")) << out;
  EXPECT_TRUE(has(out, "ground truth: no object (a pseudo-object)")) << out;
  EXPECT_TRUE(has(out, "cause: pseudo-object (space no sensor sees)\n")) << out;
  EXPECT_TRUE(has(out, "fix: space every sensor's view is blocked from")) << out;
  EXPECT_FALSE(has(out, "without a reading")) << out;
}

TEST(ExplainCommand, NamesAStopByATrueObject) {
  int status = 0;
  const std::string out = explain("explain_true_object.yaml", "", status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_TRUE(has(out, "ground truth: a real object")) << out;
  EXPECT_TRUE(has(out, "cause: true object\n")) << out;
  EXPECT_TRUE(has(out, "fix: an object is in the robot's path")) << out;
}

TEST(ExplainCommand, NamesABlindSpotAtTheRobotAndTheOccluderThatMakesIt) {
  int status = 0;
  const std::string out = explain("explain_blind_spot.yaml", "", status);
  ASSERT_EQ(status, 0) << out;
  // The robot's segments in cam0-2 with the pole's in cam3, which stands in front of the robot's
  // base there (about 1.7 m nearer to cam3).
  EXPECT_TRUE(has(out, "of a known body, in the centre")) << out;
  EXPECT_TRUE(has(out, "intersected with cam3's segment ")) << out;
  EXPECT_TRUE(has(out, " of an object at a known body (")) << out;
  EXPECT_TRUE(has(out, "cause: blind spot at the robot (behind it and an object beside it)\n")) << out;
  EXPECT_TRUE(has(out, "fix: cam3 (its segment ")) << out;
  EXPECT_TRUE(has(out, "an object in front of or beside the robot")) << out;
  EXPECT_TRUE(has(out, "add a sensor that sees past the object to that side of the body")) << out;
  EXPECT_FALSE(has(out, "check the calibration")) << out;  // not the robot's own pixels unrecognised
  // The pole is the cause: without it the same cycle is safe.
  const std::string dir = testing::temp_dir();
  const std::string cell = testing::read_text(testing::source_path("tests/tools/data/explain_blind_spot.yaml"));
  std::string without;
  for (size_t at = 0, end; at < cell.size(); at = end + 1) {
    end = std::min(cell.find('\n', at), cell.size());
    const std::string line = cell.substr(at, end - at);
    if (line.find("name: pole") == std::string::npos) without += line + "\n";
  }
  ASSERT_NE(without.size(), cell.size());
  testing::write_text(dir + "/no_pole.yaml", without);
  const std::string clear = testing::cellwatch_cli("explain " + dir + "/no_pole.yaml --frame 0", status);
  std::filesystem::remove_all(dir);
  ASSERT_EQ(status, 0) << clear;
  EXPECT_TRUE(has(clear, "safe: ")) << clear;
}

TEST(ExplainCommand, SaysWhyASafeCycleIsSafe) {
  int status = 0;
  const std::string out =
      testing::cellwatch_cli("explain " + testing::source_path("tests/engine/data/pseudo_object.yaml") + " --frame 0", status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_TRUE(has(out, "safe: no obstacle near any safety zone")) << out;  // no robot, no zones
  EXPECT_TRUE(has(out, "pseudo-objects 2,")) << out;                         // Fig. 2: the crossing shadows
}

// One run for the words and the pictures (each run costs a cycle and check's renders).
TEST(ExplainCommand, NamesAStopByPixelsBeyondTheRangeAndHighlightsExactlyItsPixels) {
  const auto dir = std::filesystem::temp_directory_path() / ("cellwatch_explain_" + std::to_string(::getpid()));
  int status = 0;
  const std::string out = explain("explain_beyond_range.yaml", "--zoom 3 --out " + dir.string(), status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_TRUE(has(out, "unsafe: fused object ")) << out;
  EXPECT_TRUE(has(out, "without a reading, beyond the 3.5 m range")) << out;
  EXPECT_TRUE(has(out, "cause: pixels beyond range\n")) << out;
  EXPECT_TRUE(has(out, "fix: cam0 sees beyond its 3.5 m range: raise sensors[0].range[1]")) << out;
  EXPECT_TRUE(has(out, "warning [no_reading] cam0:")) << out;  // the mechanical advice of `check`

  // "it is cam0's segment 0 — 2,466 pixels with ..., in the centre (pixels 0-63 x 0-45)"
  const auto at = out.find("it is cam0's segment ");
  ASSERT_NE(at, std::string::npos) << out;
  const std::string rest = out.substr(at);
  int segment = -1, u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  char digits[32] = {};
  ASSERT_EQ(std::sscanf(rest.c_str(), "it is cam0's segment %d \xe2\x80\x94 %31[0-9,] pixels", &segment, digits), 2) << rest;
  std::string count = digits;
  count.erase(std::remove(count.begin(), count.end(), ','), count.end());
  const long pixels = std::stol(count);
  const auto box = rest.find("(pixels ");
  ASSERT_NE(box, std::string::npos);
  ASSERT_EQ(std::sscanf(rest.c_str() + box, "(pixels %d-%d x %d-%d)", &u0, &u1, &v0, &v1), 4) << rest;
  EXPECT_TRUE(has(out, "cam0.png (64x48 pixels at 3x; segment " + std::to_string(segment) + " highlighted)")) << out;

  int w = 0, h = 0;
  std::vector<uint8_t> rgb;
  read_rgb_png((dir / "cam0.png").string(), w, h, rgb);
  ASSERT_EQ(w, 64 * 3);
  ASSERT_EQ(h, 48 * 3);
  long red = 0;
  int x0 = w, x1 = -1, y0 = h, y1 = -1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const uint8_t* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
      if (p[0] != 255 || p[1] != 0 || p[2] != 0) continue;
      ++red;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  EXPECT_EQ(red, pixels * 9);  // every pixel of the segment, 3x3 each, and no other
  EXPECT_EQ(x0, u0 * 3);
  EXPECT_EQ(x1, u1 * 3 + 2);
  EXPECT_EQ(y0, v0 * 3);
  EXPECT_EQ(y1, v1 * 3 + 2);

  // The cell's views: a valid picture with the marked object's black outline.
  read_rgb_png((dir / "cell.png").string(), w, h, rgb);
  EXPECT_GT(w, 900);
  EXPECT_GT(h, 100);
  long black = 0;
  for (size_t p = 0; p + 2 < rgb.size(); p += 3) black += rgb[p] == 0 && rgb[p + 1] == 0 && rgb[p + 2] == 0;
  EXPECT_GT(black, 100);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cellwatch
