// `cellwatch picture`: a top view of one cycle of the paper's Fig. 2 scene, with its pseudo-object.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <octomap/OcTree.h>

#include "tests/support/property.h"

namespace cellwatch {
namespace {

unsigned be32(const unsigned char* p) { return (p[0] << 24) | (p[1] << 16) | (p[2] << 8) | p[3]; }

TEST(PictureCommand, DrawsTheCycleFromAbove) {
  const auto png = std::filesystem::temp_directory_path() / ("cellwatch_picture_" + std::to_string(::getpid()) + ".png");
  const auto bt = std::filesystem::temp_directory_path() / ("cellwatch_picture_" + std::to_string(::getpid()) + ".bt");
  const std::string cmd = std::string(CELLWATCH_BINARY) + " picture " +
                          testing::source_path("tests/engine/data/pseudo_object.yaml") + " --out " + png.string() +
                          " --size 400 --octomap " + bt.string() + " --resolution 0.05 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[1024];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  ASSERT_EQ(p ? pclose(p) : -1, 0) << out;
  // The summary: two real fused objects and at least one pseudo-object (Fig. 2).
  int fused = -1, pseudo = -1;
  const auto at = out.find("safe; ");
  ASSERT_NE(at, std::string::npos) << out;
  ASSERT_EQ(std::sscanf(out.c_str() + at, "safe; %d fused objects (%d pseudo)", &fused, &pseudo), 2) << out;
  EXPECT_GE(pseudo, 1);
  EXPECT_GE(fused - pseudo, 2);  // the two boxes
  // A PNG: the top view (401 pixels wide, its longer side) over the side view, the legend beside them.
  std::ifstream in(png, std::ios::binary);
  unsigned char header[24];
  ASSERT_TRUE(in.read(reinterpret_cast<char*>(header), 24));
  EXPECT_EQ(std::string(reinterpret_cast<char*>(header + 1), 3), "PNG");
  const unsigned w = be32(header + 16), h = be32(header + 20);
  EXPECT_GT(w, 401u + 100u);
  EXPECT_GT(h, 401u);
  std::filesystem::remove(png);
  // The diagnostic occupancy map: box_a's near face is occupied, the air in front of it free, and
  // the pseudo-object's place — behind both boxes from both sensors — unknown (never observed).
  octomap::OcTree tree(bt.string());
  const auto* surface = tree.search(1.4, 0.99, 0.5);  // box_a spans y 1.0..1.4; cam0 looks along +y
  ASSERT_NE(surface, nullptr);
  EXPECT_TRUE(tree.isNodeOccupied(surface));
  const auto* air = tree.search(1.4, 0.5, 0.5);
  ASSERT_NE(air, nullptr);
  EXPECT_FALSE(tree.isNodeOccupied(air));
  EXPECT_EQ(tree.search(1.3, 3.0, 0.3), nullptr);
  std::filesystem::remove(bt);
}

}  // namespace
}  // namespace cellwatch
