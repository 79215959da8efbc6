#include "sensors/config_node.h"

#include <gtest/gtest.h>

#include "sensors/config_error.h"
#include "tests/support/errors.h"

namespace cellwatch {
namespace {

using testing::error_of;

const char* kText = R"(
cell: {clip_box: {min: [0, 0, 0], max: [2, 3, 2.5]}}
sensors:
  - name: cam0
    fov_deg: [40]
    range: [0.2, abc]
    sigma: -1
)";

TEST(ConfigNode, ReadsTypedValuesAndPaths) {
  const auto root = ConfigNode::parse(kText, "cell.yaml");
  const Vec3 hi = root["cell"]["clip_box"]["max"].as_vec3();
  EXPECT_EQ(hi, (Vec3{2, 3, 2.5}));
  EXPECT_EQ(root["sensors"][0]["name"].as_string(), "cam0");
  EXPECT_EQ(root["sensors"][0]["range"].path(), "sensors[0].range");
  EXPECT_EQ(root["sensors"].size(), 1u);
  EXPECT_EQ(root["sensors"][0].get("rate", 15.0), 15.0);
  EXPECT_EQ(root["cell"].keys(), std::vector<std::string>{"clip_box"});
}

TEST(ConfigNode, ErrorsNameFileKeyAndValue) {
  const auto root = ConfigNode::parse(kText, "cell.yaml");
  const auto cam = root["sensors"][0];
  EXPECT_EQ(error_of([&] { cam["fov_deg"].as_doubles(2); }),
            "cell.yaml: sensors[0].fov_deg: expected 2 numbers, got [40]");
  EXPECT_EQ(error_of([&] { cam["range"].as_doubles(2); }),
            "cell.yaml: sensors[0].range: expected a list of numbers, got [0.2, abc]");
  EXPECT_EQ(error_of([&] { cam["sigma"].as_non_negative(); }),
            "cell.yaml: sensors[0].sigma: expected a non-negative number, got -1");
  EXPECT_EQ(error_of([&] { cam["pose"].as_vec3(); }), "cell.yaml: sensors[0].pose: missing (expected 3 numbers)");
  EXPECT_EQ(error_of([&] { root["sensors"][3]["name"].as_string(); }),
            "cell.yaml: sensors[3].name: missing (expected a string)");
  EXPECT_EQ(error_of([&] { cam.check_keys({"name", "fov_deg", "range"}); }),
            "cell.yaml: sensors[0].sigma: unknown key 'sigma' (allowed here: name, fov_deg, range)");
}

TEST(ConfigNode, SyntaxAndFileErrorsNameTheFile) {
  EXPECT_EQ(error_of([] { ConfigNode::load_file("/nonexistent/x.yaml"); }), "/nonexistent/x.yaml: cannot open file");
  const std::string e = error_of([] { ConfigNode::parse("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_EQ(e.rfind("bad.yaml: YAML syntax error at line", 0), 0u) << e;
}

// Found by fuzzing: a non-scalar key's conversion threw YAML::BadConversion past every loader.
TEST(ConfigNode, KeysThatAreNotNamesAreConfigErrors) {
  const ConfigNode root = ConfigNode::parse("camera_name: cam0\n? [a, {b: c}]\n: 3\n", "cam.yaml");
  EXPECT_EQ(error_of([&] { root.check_keys({"camera_name"}); }),
            "cam.yaml: (top level): expected names as keys, got the key [a, {b: c}]");
}

TEST(ConfigNode, ResolvesPathsRelativeToTheFile) {
  const auto root = ConfigNode::parse("a: 1", "/data/cells/paper.yaml");
  EXPECT_EQ(root.resolve_path("../robots/rx160.urdf"), "/data/robots/rx160.urdf");
  EXPECT_EQ(root.resolve_path("/abs/x.stl"), "/abs/x.stl");
}

}  // namespace
}  // namespace cellwatch
