// `cellwatch view`: the page of a dumped run, opened in headless Chromium (Debian's chromium; the
// test is skipped, saying so, when it is not installed), shows the report's objects; and the page
// is written from what the report holds (selection, escaping, errors naming file, line and key).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/png_image.h"
#include "tests/support/property.h"
#include "tests/support/temp_dir.h"
#include "tests/tools/cellwatch_cli.h"
#include "tests/tools/recording_support.h"
#include "tests/tools/report_geometry.h"
#include "tools/geometry_file.h"

namespace cellwatch {
namespace {

using nlohmann::json;

using testing::read_text;

// The text between `begin` and the next `end` after it ("" when absent).
std::string between(const std::string& s, const std::string& begin, const std::string& end) {
  const size_t a = s.find(begin);
  if (a == std::string::npos) return "";
  const size_t b = s.find(end, a + begin.size());
  return b == std::string::npos ? "" : s.substr(a + begin.size(), b - a - begin.size());
}

// The run's data as the page holds it.
json page_data(const std::string& html) {
  return json::parse(between(html, "<script id=\"run-data\" type=\"application/json\">", "</script>"));
}

std::string chromium_path() {
  for (const char* name : {"chromium", "chromium-browser"}) {
    const std::string cmd = std::string("command -v ") + name + " 2>/dev/null";
    FILE* p = popen(cmd.c_str(), "r");
    char buf[512] = {};
    const bool found = p && fgets(buf, sizeof buf, p);
    if (p) pclose(p);
    if (found) {
      std::string path(buf);
      while (!path.empty() && (path.back() == '\n' || path.back() == '\r')) path.pop_back();
      return path;
    }
  }
  return "";
}

TEST(ViewCommand, HeadlessChromiumShowsTheReportsObjectsAtAFrame) {
  const std::string chromium = chromium_path();
  if (chromium.empty() && std::getenv("CELLWATCH_REQUIRE_CHROMIUM"))
    FAIL() << "chromium is not installed and CELLWATCH_REQUIRE_CHROMIUM is set (CI): scripts/setup installs it";
  if (chromium.empty())
    GTEST_SKIP() << "chromium is not installed (Debian: apt-get install chromium; scripts/setup installs it): "
                    "the page of `cellwatch view` is not opened";
  const std::string dir = testing::temp_dir();
  const std::string report = dir + "/run.jsonl", html = dir + "/run.html", shot = dir + "/frame.png";
  int status = 0;
  // Frames 5-7 of the paper cell: 7 has fused objects, a closest pair and ground truth.
  std::string out = testing::cellwatch_cli("run " + testing::source_path("scenarios/paper_cell.yaml") +
                                               " --start 5 --frames 3 --dump --report " + report, status);
  ASSERT_EQ(status, 0) << out;
  out = testing::cellwatch_cli("view " + report + " --out " + html, status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("3 cycles, ground truth"), std::string::npos) << out;

  const std::vector<json> lines = testing::read_report_lines(report);
  ASSERT_EQ(lines.size(), 3u);
  const json& line = lines[2];
  const long frame = line["frame"].get<long>();
  int objects = 0, pseudo = 0;
  for (const json& o : line["fused_objects"]) {
    objects += o.value("class", "") == "object";
    pseudo += o.value("class", "") == "pseudo";
  }
  ASSERT_GT(line["counts"]["fused"].get<int>(), 0) << "the frame must show fused objects";
  ASSERT_FALSE(line["closest"].is_null());
  // The dump's viewer keys: the cell once, on the first line; the closest pair's points, as far
  // apart as the reported distance.
  EXPECT_EQ(lines[0]["cell"]["sensors"].size(), 2u);
  EXPECT_FALSE(lines[1].contains("cell"));
  const json& points = line["closest_points"];
  ASSERT_EQ(points.size(), 2u);
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += std::pow(points[0][i].get<double>() - points[1][i].get<double>(), 2);
  EXPECT_NEAR(std::sqrt(d2), line["min_distance"].get<double>(), 1e-6);

  // One browser start: the page steps to the frame named in its address, the DOM (with the page's
  // own state) goes to stdout, the screenshot to a file. SwiftShader draws WebGL without a GPU.
  const std::string cmd = "timeout 120 " + chromium + " --headless --no-sandbox --user-data-dir=" + dir +
                          "/profile --no-first-run --disable-extensions --disable-background-networking "
                          "--disable-component-update --enable-unsafe-swiftshader --use-angle=swiftshader "
                          "--window-size=1000,640 --virtual-time-budget=4000 --screenshot=" + shot +
                          " --dump-dom 'file://" + html + "#frame=" + std::to_string(frame) + "' 2>" + dir + "/chromium.log";
  std::string dom;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[65536];
  size_t n = 0;
  while (p && (n = fread(buf, 1, sizeof buf, p)) > 0) dom.append(buf, n);
  ASSERT_EQ(p ? pclose(p) : -1, 0) << cmd << "\n" << read_text(dir + "/chromium.log");
  const std::string state_text = between(dom, "<pre id=\"state\">", "</pre>");
  ASSERT_FALSE(state_text.empty()) << "no state in the page's DOM; chromium said:\n" << read_text(dir + "/chromium.log");
  const json state = json::parse(state_text);
  EXPECT_TRUE(state["ready"].get<bool>()) << state;
  EXPECT_TRUE(state["webgl"].get<bool>()) << state;
  EXPECT_EQ(state["cycles"], 3);
  EXPECT_EQ(state["frame"], frame);
  EXPECT_EQ(state["fused"], line["counts"]["fused"]);
  EXPECT_EQ(state["fused"].get<size_t>(), line["fused_objects"].size());
  EXPECT_EQ(state["obstacles"], objects);
  EXPECT_EQ(state["pseudo"], pseudo);
  EXPECT_EQ(state["known"], line["counts"]["known"]);
  EXPECT_EQ(state["zones"], line["counts"]["zones"]);
  EXPECT_EQ(state["sensors"], 2);
  EXPECT_TRUE(state["closest_line"].get<bool>());

  // The screenshot shows the scene: in the 3-D view (left of the side panel, above the timeline)
  // a good share of pixels is not the page's background, and the fused objects' red or violet is there.
  const testing::RgbImage image = testing::read_png_rgb(shot);
  ASSERT_EQ(image.width, 1000) << shot;
  ASSERT_EQ(image.height, 640) << shot;
  int drawn = 0, coloured = 0, total = 0;
  for (int y = 0; y < image.height - 150; ++y)
    for (int x = 0; x < image.width - 300; ++x) {
      const unsigned char* c = &image.pixels[3 * (static_cast<size_t>(y) * image.width + x)];
      ++total;
      drawn += std::abs(c[0] - 0xf4) + std::abs(c[1] - 0xf5) + std::abs(c[2] - 0xf7) > 24;
      coloured += c[0] > c[1] + 60 && c[2] < c[0] + 40;  // red to violet: much more red than green
    }
  EXPECT_GT(drawn, total / 20) << "the 3-D view looks empty: " << shot;
  EXPECT_GT(coloured, 50) << "no fused object's red or violet in " << shot;
  std::printf("screenshot: %s (%d of %d pixels of the 3-D view drawn, %d red or violet)\n", shot.c_str(), drawn, total, coloured);
}

// A small dumped report: `count` cycles, frames 10.., one tetrahedron per fused object.
json tetrahedron() {
  return {{"vertices", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, {"faces", {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}}};
}

std::string write_report(const std::string& dir, int count, bool dump = true) {
  const std::string path = dir + "/report.jsonl";
  std::ofstream out(path);
  for (int k = 0; k < count; ++k) {
    json line = {{"frame", 10 + k}, {"time", k / 15.0}, {"safe", k != 1}, {"reason_code", k == 1 ? "collision" : "none"},
                 {"reason", k == 1 ? json("object </script><!-- <b>x</b> meets zone 0") : json(nullptr)},
                 {"min_distance", k == 1 ? json(0.0) : json(0.25 * k)}, {"velocity_scale", 0.1 * k},
                 {"closest", {{"zone", 0}, {"object", 0}, {"explain", {{"segments", json::array()}}}}},
                 {"collision", nullptr}, {"counts", {{"fused", 1}, {"known", 0}, {"zones", 1}}}};
    if (dump) {
      line["fused_objects"] = json::array({tetrahedron()});
      line["known_volumes"] = json::array();
      line["safety_zones"] = json::array({tetrahedron()});
      line["closest_points"] = {{0, 0, 0}, {1, 1, 1}};
    }
    out << line.dump() << "\n";
  }
  return path;
}

TEST(ViewCommand, PageHoldsTheSelectedCyclesAndItsTextCannotEndAScript) {
  const std::string dir = testing::temp_dir();
  const std::string report = write_report(dir, 7), html = dir + "/page.html";
  int status = 0;
  const std::string out = testing::cellwatch_cli("view " + report + " --out " + html + " --start 11 --frames 5 --every 2", status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("3 cycles"), std::string::npos) << out;
  EXPECT_NE(out.find("no cell geometry"), std::string::npos) << out;
  const std::string page = read_text(html);
  // Three script elements (three.js, the data, the viewer), each closed once: the reason's
  // "</script><!--" stays inside its string.
  size_t closes = 0;
  for (size_t at = page.find("</script"); at != std::string::npos; at = page.find("</script", at + 1)) ++closes;
  EXPECT_EQ(closes, 3u);
  // Nothing is loaded: outside the script elements' text no element names a source.
  std::string markup;
  for (size_t at = 0; at < page.size();) {
    const size_t open = page.find("<script", at);
    const size_t body = open == std::string::npos ? std::string::npos : page.find('>', open);
    markup += page.substr(at, body == std::string::npos ? std::string::npos : body + 1 - at);
    if (body == std::string::npos) break;
    at = page.find("</script>", body);
  }
  for (const char* attribute : {"src=", "href=", "@import", "url("}) EXPECT_EQ(markup.find(attribute), std::string::npos) << attribute;
  const json data = page_data(page);
  ASSERT_EQ(data["cycles"].size(), 3u);
  EXPECT_EQ(data["cycles"][0]["frame"], 11);  // frames 11..15, every second one
  EXPECT_EQ(data["cycles"][1]["frame"], 13);
  EXPECT_EQ(data["cycles"][2]["frame"], 15);
  EXPECT_EQ(data["cycles"][0]["reason"], "object </script><!-- <b>x</b> meets zone 0");
  EXPECT_FALSE(data["cycles"][0].contains("explain"));
  EXPECT_EQ(data["cycles"][0]["closest"], (json{{"zone", 0}, {"object", 0}}));
  const json& mesh = data["cycles"][1]["fused"][0];
  EXPECT_EQ(mesh["v"], (json{0, 0, 0, 1000, 0, 0, 0, 1000, 0, 0, 0, 1000}));  // millimetres
  EXPECT_EQ(mesh["f"], (json{0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}));
  EXPECT_TRUE(data["cell"].is_null());
  EXPECT_FALSE(data["truth"].get<bool>());
}

TEST(ViewCommand, BadReportsAreErrorsNamingTheFileLineAndKey) {
  const std::string dir = testing::temp_dir();
  int status = 0;
  const std::string plain = write_report(dir, 2, false);
  std::string out = testing::cellwatch_cli("view " + plain + " --out " + dir + "/a.html", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find(plain + ":1: no geometry"), std::string::npos) << out;
  EXPECT_NE(out.find("--dump"), std::string::npos) << out;

  json bad = json::parse(read_text(write_report(dir, 1)));
  bad["fused_objects"][0]["faces"][2][1] = 9;
  const std::string path = dir + "/bad.jsonl";
  std::ofstream(path) << bad.dump() << "\n";
  out = testing::cellwatch_cli("view " + path + " --out " + dir + "/b.html", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find(path + ":1: fused_objects[0].faces: index 9 is outside the 4 vertices"), std::string::npos) << out;

  // Meshes in a geometry file: none named, or an id it does not hold.
  json refs = json::parse(read_text(write_report(dir, 1)));
  refs["fused_objects"][0]["vertices"] = 0;
  refs["fused_objects"][0]["faces"] = 7;
  std::ofstream(path) << refs.dump() << "\n";
  out = testing::cellwatch_cli("view " + path + " --out " + dir + "/b.html", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find(path + ":1: fused_objects[0]: the mesh refers to a geometry file, but the report's first line names none"),
            std::string::npos) << out;
  {
    tools::GeometryFileWriter w(dir + "/bad.geom");
    const Vec3 v[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const std::array<int, 3> f[1] = {{0, 1, 2}};
    w.vertices(v);
    w.faces(f);
  }
  refs["geometry"] = "bad.geom";
  std::ofstream(path) << refs.dump() << "\n";
  out = testing::cellwatch_cli("view " + path + " --out " + dir + "/b.html", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find(path + ":1: fused_objects[0]: " + dir + "/bad.geom: no block 7 (the file has 2)"), std::string::npos) << out;

  std::ofstream(path) << "{\"frame\": 0, \n";
  out = testing::cellwatch_cli("view " + path + " --out " + dir + "/c.html", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find(path + ":1: "), std::string::npos) << out;

  out = testing::cellwatch_cli("view " + write_report(dir, 3) + " --out " + dir + "/d.html --start 99", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("no cycle to show at or after frame 99"), std::string::npos) << out;
}

}  // namespace
}  // namespace cellwatch
