#include "sensors/joint_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "tests/sensors/sensors_test_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::error_of;

TEST(JointLog, WritesExactlyAndInterpolatesByName) {
  auto rng = testing::test_rng();
  const std::string path = testing::temp_dir() + "/joints.csv";
  const std::vector<std::string> names = {"a", "b", "gripper"};
  std::vector<double> times;
  std::vector<std::vector<double>> values;
  {
    JointLogWriter w(path, names);
    double t = testing::uniform(rng, -1, 1);
    for (int k = 0; k < 50; ++k) {
      t += testing::uniform(rng, 1e-3, 0.2);
      std::vector<double> q = {testing::uniform(rng, -3, 3), testing::uniform(rng, -3, 3), testing::uniform(rng, 0, 0.1)};
      w.write(t, q);
      times.push_back(t);
      values.push_back(q);
    }
    EXPECT_EQ(error_of([&] { w.write(t, values[0]); }).find(path + ": sample time"), 0u);
  }
  const JointLog log = JointLog::load(path);
  ASSERT_EQ(log.sample_count(), 50);
  EXPECT_EQ(log.joint_names(), names);
  // The model's order differs from the log's; the gripper is not the model's.
  const std::vector<std::string> model = {"b", "a"};
  const std::vector<int> columns = log.columns_for(model);
  std::vector<double> q(2);
  EXPECT_TRUE(std::isnan(log.sample(times[0] - 1e-9, columns, q)));
  for (int k = 0; k < 50; ++k) {
    // At a sample: its values exactly.
    EXPECT_EQ(log.sample(times[k], columns, q), times[k]);
    EXPECT_EQ(q[0], values[k][1]);
    EXPECT_EQ(q[1], values[k][0]);
    if (k + 1 < 50) {
      // Between samples: linear.
      const double s = testing::uniform(rng, 0, 1), t = times[k] + s * (times[k + 1] - times[k]);
      EXPECT_EQ(log.sample(t, columns, q), times[k]);
      EXPECT_NEAR(q[1], values[k][0] + (t - times[k]) / (times[k + 1] - times[k]) * (values[k + 1][0] - values[k][0]), 1e-12);
    }
  }
  // After the last sample: held.
  EXPECT_EQ(log.sample(times.back() + 5, columns, q), times.back());
  EXPECT_EQ(q[0], values.back()[1]);
  EXPECT_EQ(error_of([&] { log.columns_for(std::vector<std::string>{"a", "elbow"}); }),
            path + ": no column for the robot's joint 'elbow'");
}

TEST(JointLog, ErrorsNameFileLineAndValue) {
  const std::string path = testing::temp_dir() + "/joints.csv";
  auto with = [&](const std::string& text) {
    std::ofstream(path) << text;
    return error_of([&] { JointLog::load(path); });
  };
  EXPECT_EQ(with("# comment\ntime,j1,j2\n0,1,2\n0.1,1,2\n"), "");
  EXPECT_EQ(with("t,j1\n"), path + ": line 1: expected the header time,<joint name>,..., got 't,j1'");
  EXPECT_EQ(with("time,j1,j1\n"), path + ": line 1: joint 'j1' appears twice");
  EXPECT_EQ(with("time,j1\n0,1\n0,2\n"), path + ": line 3: times must increase, got 0 after 0");
  EXPECT_EQ(with("time,j1\n0,x\n"), path + ": line 2: joint 'j1': expected a finite number, got 'x'");
  EXPECT_EQ(with("time,j1\n0,nan\n"), path + ": line 2: joint 'j1': expected a finite number, got 'nan'");
  EXPECT_EQ(with("time,j1\n0,1,2\n"), path + ": line 2: expected 2 values, got 3");
  EXPECT_EQ(with(""), path + ": no header line time,<joint name>,...");
}

}  // namespace
}  // namespace cellwatch
