#include "sensors/truth_log.h"

#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "sensors/person.h"
#include "tests/sensors/sensors_test_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::error_of;

TEST(TruthLog, RecordsEveryPartsShapeAndPoseExactly) {
  auto rng = testing::test_rng();
  const std::string dir = testing::temp_dir();
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::vector<SceneObject> objects;
  objects.push_back(SceneObject::rigid("crate", 0, Shape::box({0.3, 0.4, 0.5}), testing::random_rotation(rng),
                                       LinearMotion({0, 2}, {{0, 0, 0}, {1, 2, 3}})));
  objects.push_back(SceneObject::rigid("ball", 1, Shape::sphere(0.1), Mat3::identity(), LinearMotion({0}, {{1, 1, 1}})));
  objects.push_back(SceneObject::rigid("pipe", 2, Shape::cylinder(0.05, 1), Mat3::identity(), LinearMotion({0}, {{0, 0, 0}})));
  objects.push_back(SceneObject::rigid("part", 3, Shape::from_mesh(mesh), Mat3::identity(), LinearMotion({0}, {{0, 0, 0}})));
  PersonConfig walker;
  walker.path = {{0, 0, 0}, {2, 0, 0}};
  objects.push_back(SceneObject::person("worker", 4, walker));
  const std::vector<double> times = {0, 0.4, 1.3};
  {
    TruthLogWriter w(dir, objects);
    for (size_t k = 0; k < times.size(); ++k) w.write(static_cast<int>(10 + k), times[k]);
  }
  ASSERT_TRUE(TruthLog::exists(dir));
  const TruthLog log = TruthLog::load(dir);
  ASSERT_EQ(log.objects().size(), objects.size());
  EXPECT_EQ(log.find_frame(11), 1);
  EXPECT_EQ(log.find_frame(3), -1);
  for (size_t k = 0; k < times.size(); ++k) {
    const auto poses = log.poses(static_cast<int>(k));
    size_t p = 0;
    for (size_t o = 0; o < objects.size(); ++o) {
      EXPECT_EQ(log.objects()[o].name, objects[o].name());
      const std::vector<PlacedShape> truth = objects[o].primitives(times[k]);
      ASSERT_EQ(log.objects()[o].parts.size(), truth.size());
      for (size_t i = 0; i < truth.size(); ++i, ++p) {
        const Shape& s = log.objects()[o].parts[i];
        EXPECT_EQ(s.type, truth[i].shape.type);
        EXPECT_EQ(s.size, truth[i].shape.size);
        EXPECT_EQ(s.radius, truth[i].shape.radius);
        EXPECT_EQ(s.length, truth[i].shape.length);
        if (s.type == ShapeType::mesh) {
          EXPECT_EQ(s.mesh->vertices, mesh->vertices);
        }
        EXPECT_EQ(poses[p].t, truth[i].X_WP.t);
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) EXPECT_EQ(poses[p].R.m[r][c], truth[i].X_WP.R.m[r][c]);
      }
    }
  }
  remove_truth_log(dir);
  EXPECT_FALSE(TruthLog::exists(dir));
}

TEST(TruthLog, ErrorsNameFileAndLine) {
  const std::string dir = testing::temp_dir();
  std::ofstream(dir + "/ground_truth.yaml") << "format: cellwatch-ground-truth-1\nobjects:\n  - {name: a, parts: [{box: [1, 1, 1]}]}\n";
  std::ofstream(dir + "/ground_truth.csv") << "0,0,1,0,0,0,1,0,0,0,1,0,0,0\n1,0.1,1,0,0\n";
  EXPECT_EQ(error_of([&] { TruthLog::load(dir); }),
            dir + "/ground_truth.csv: line 2: expected 14 values (frame, time, 12 per part), got 5");
  std::ofstream(dir + "/ground_truth.yaml") << "format: cellwatch-ground-truth-1\nobjects:\n  - {name: a, parts: [{cone: 1}]}\n";
  EXPECT_EQ(error_of([&] { TruthLog::load(dir); }).find(dir + "/ground_truth.yaml: objects[0].parts[0]"), 0u);
}

}  // namespace
}  // namespace cellwatch
