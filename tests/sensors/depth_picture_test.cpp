#include "sensors/depth_picture.h"

#include <gtest/gtest.h>

namespace cellwatch {
namespace {

TEST(DepthPicture, ColoursInvalidAndOutlines) {
  DepthImage d(3, 2, 1.0f);
  d.at(0, 0) = 0.0f;           // near end: blue-ish
  d.at(1, 0) = 2.0f;           // far end: red-ish
  d.at(2, 0) = kInvalidDepth;  // black
  IdImage ids(3, 2, 0);
  ids.at(2, 1) = 5;  // boundary between (1,1) and (2,1), and between (2,0) and (2,1)
  PictureOptions o;
  o.near = 0;
  o.far = 2;
  o.scale = 2;
  std::vector<uint8_t> rgb;
  int w = 0, h = 0;
  depth_picture(d, &ids, o, rgb, w, h);
  ASSERT_EQ(w, 6);
  ASSERT_EQ(h, 4);
  auto px = [&](int x, int y) { return &rgb[(static_cast<size_t>(y) * w + x) * 3]; };
  EXPECT_GT(px(0, 0)[2], px(0, 0)[0]);  // near: more blue than red
  EXPECT_GT(px(2, 0)[0], px(2, 0)[2]);  // far: more red than blue
  EXPECT_EQ(px(4, 0)[0] + px(4, 0)[1] + px(4, 0)[2], 0);  // invalid: black
  // Outline on the last output column of pixel (1,1) and the last output row of pixel (2,0).
  EXPECT_EQ(px(3, 2)[0], 255);
  EXPECT_EQ(px(3, 3)[1], 255);
  EXPECT_NE(px(2, 2)[0] + px(2, 2)[1] + px(2, 2)[2], 3 * 255);
  EXPECT_EQ(px(4, 1)[0], 255);
  EXPECT_EQ(px(5, 1)[2], 255);
  double near = 0, far = 0;
  ASSERT_TRUE(depth_quantiles(d, 0, 1, near, far));
  EXPECT_EQ(near, 0);
  EXPECT_EQ(far, 2);
  EXPECT_FALSE(depth_quantiles(DepthImage(2, 2, kInvalidDepth), 0, 1, near, far));
}

TEST(DepthPicture, TurboEnds) {
  uint8_t lo[3], hi[3], mid[3];
  turbo(0.05, lo);
  turbo(0.95, hi);
  turbo(0.5, mid);
  EXPECT_GT(lo[2], lo[0]);  // indigo
  EXPECT_GT(hi[0], hi[2]);  // dark red
  EXPECT_GT(mid[1], 200);   // bright green-yellow in the middle
}

}  // namespace
}  // namespace cellwatch
