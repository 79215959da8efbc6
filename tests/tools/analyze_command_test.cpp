// `cellwatch analyze`: runs the Python package's cellwatch.analyze on a short dumped run of the
// paper cell (the verb runs the scenario; one Python start, the costly part: a report as input
// differs only in the module's arguments) — its PNGs decode, its page embeds them byte for byte
// and its numbers are the report's; without Python's pieces it names what is missing. Skipped, saying so, when the package is not built, or when Python lacks
// numpy or matplotlib (CELLWATCH_REQUIRE_MATPLOTLIB=1 makes that a failure).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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

namespace cellwatch {
namespace {

using nlohmann::json;

using testing::read_text;

std::string base64(const std::string& bytes) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out += kDigits[(v >> k) & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += two ? kDigits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

const char* const kPictures[] = {"pseudo_rate.png",     "heat_pseudo_top.png", "heat_pseudo_side.png",
                                 "heat_stops_top.png",  "heat_stops_side.png", "causes.png",
                                 "fig5.png"};

// The page's numbers (its <script id="numbers">), after checking that it is one whole page that
// holds every picture of `dir` as a data URI of the file's bytes.
json checked_page(const std::string& dir) {
  const std::string page = read_text(dir + "/index.html");
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u) << "index.html is not an HTML page";
  EXPECT_NE(page.find("</html>"), std::string::npos) << "index.html is cut short";
  for (const char* name : kPictures) {
    const std::string path = dir + "/" + name;
    const testing::RgbImage png = testing::read_png_rgb(path);
    const int w = png.width, h = png.height;
    EXPECT_GT(w, 100) << name << " does not decode as a PNG";
    EXPECT_GT(h, 100) << name;
    EXPECT_NE(page.find("src=\"data:image/png;base64," + base64(read_text(path)) + "\""), std::string::npos)
        << name << " is not embedded in index.html byte for byte";
  }
  const std::string open = "<script type=\"application/json\" id=\"numbers\">";
  const size_t a = page.find(open), b = page.find("</script>", a);
  if (a == std::string::npos || b == std::string::npos) {
    ADD_FAILURE() << "index.html has no numbers";
    return json::object();
  }
  return json::parse(page.substr(a + open.size(), b - a - open.size()));
}

bool python_missing(const std::string& out) { return out.find("cellwatch analyze needs Python 3") != std::string::npos; }

TEST(AnalyzeCommand, RunsAScenarioWithDumpsIntoValidPicturesAndAPage) {
#if !CELLWATCH_TEST_ANALYZE
  GTEST_SKIP() << "the Python package is not built here (-DCELLWATCH_BUILD_PYTHON=OFF, or a sanitizer build, whose "
                  "extension needs the ASan runtime preloaded: python.pytest does that)";
#endif
  const std::string scenario_out = testing::temp_dir() + "/analysis";
  int status = 0;
  // Frames 5-7 of the paper cell: fused objects and ground truth, a few seconds of Python at most.
  std::string out = testing::cellwatch_cli(
      "analyze " + testing::source_path("scenarios/paper_cell.yaml") + " --start 5 --frames 3 --out " + scenario_out,
      status);
  if (python_missing(out) && std::getenv("CELLWATCH_REQUIRE_MATPLOTLIB"))
    FAIL() << "CELLWATCH_REQUIRE_MATPLOTLIB is set (CI): " << out;
  if (python_missing(out)) GTEST_SKIP() << out;
  ASSERT_EQ(status, 0) << out;
  const std::vector<json> lines = testing::read_report_lines(scenario_out + "/report.jsonl");
  ASSERT_EQ(lines.size(), 3u) << "the scenario is run with --start 5 --frames 3";
  EXPECT_NEAR(lines[0]["time"].get<double>(), 5.0 / 15, 1e-6) << "frame 5 at the paper cell's 15 Hz";
  EXPECT_TRUE(lines[2].contains("fused_objects")) << "the scenario is run with --dump";
  int unsafe = 0;
  for (const json& line : lines) unsafe += !line["safe"].get<bool>();
  const json numbers = checked_page(scenario_out);
  EXPECT_EQ(numbers.value("cycles", -1), 3);
  EXPECT_EQ(numbers.value("unsafe", -1), unsafe);
  EXPECT_EQ(numbers.value("geometry", false), true);
  EXPECT_EQ(numbers.value("ground_truth", false), true);
}

TEST(AnalyzeCommand, NamesWhatIsMissingAndRejectsOptionsOfTheOtherInput) {
  const std::string dir = testing::temp_dir();
  const std::string report = dir + "/run.jsonl";
  std::ofstream(report) << "{}\n";
  int status = 0;
  std::string out = testing::cellwatch_cli("analyze " + report + " --out " + dir + " --frames 3", status);
  EXPECT_EQ(WEXITSTATUS(status), 2) << out;
  EXPECT_NE(out.find("--frames, --start: they choose the frames of a scenario to run"), std::string::npos) << out;
  out = testing::cellwatch_cli("analyze " + testing::source_path("scenarios/paper_cell.yaml") + " --out " + dir +
                                   " --frames 0",
                               status);
  EXPECT_NE(WEXITSTATUS(status), 0) << out;
  EXPECT_NE(out.find("--frames"), std::string::npos) << out;

  setenv("CELLWATCH_PYTHON", (dir + "/no_python3").c_str(), 1);
  out = testing::cellwatch_cli("analyze " + report + " --out " + dir, status);
  EXPECT_EQ(WEXITSTATUS(status), 1) << out;
  EXPECT_NE(out.find("cellwatch analyze needs Python 3 with numpy and matplotlib"), std::string::npos) << out;
  EXPECT_NE(out.find(dir + "/no_python3 is not an executable"), std::string::npos) << out;

#if CELLWATCH_TEST_ANALYZE
  // A python3 without its site directories: no numpy, no matplotlib (the package comes from PYTHONPATH).
  const std::string bare = dir + "/bare_python3";
  std::ofstream(bare) << "#!/bin/sh\nexec python3 -S \"$@\"\n";
  std::filesystem::permissions(bare, std::filesystem::perms::owner_all);
  setenv("CELLWATCH_PYTHON", bare.c_str(), 1);
  out = testing::cellwatch_cli("analyze " + report + " --out " + dir, status);
  EXPECT_EQ(WEXITSTATUS(status), 1) << out;
  EXPECT_NE(out.find(bare + " finds no numpy, matplotlib"), std::string::npos) << out;
#endif
  unsetenv("CELLWATCH_PYTHON");
}

}  // namespace
}  // namespace cellwatch
