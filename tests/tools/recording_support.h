// Helpers of the record/replay/serve end-to-end suites: the paper cell, its recordings, the JSON
// Lines reports, and the ways a test damages a recording.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/support/property.h"
#include "tests/support/temp_dir.h"
#include "tests/tools/cellwatch_cli.h"
#include "tests/tools/report_geometry.h"

namespace cellwatch::testing {

inline std::string paper_cell() { return source_path("scenarios/paper_cell.yaml"); }

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// The report's lines without the timings (the only thing two runs of one cycle may differ in).
inline std::vector<nlohmann::json> read_report(const std::string& path) {
  std::vector<nlohmann::json> lines = read_report_lines(path);
  for (nlohmann::json& j : lines) j.erase("stage_ms");
  return lines;
}

// `cellwatch record` of the paper cell into `dir` (args: --frames, --start, --format, ...).
inline void record(const std::string& args, const std::string& dir) {
  int status = 0;
  const std::string out = cellwatch_cli("record " + paper_cell() + " " + args + " --out " + dir, status);
  ASSERT_EQ(status, 0) << out;
}

// `cellwatch replay` of the paper cell on the recording `rec` (its report written beside it).
inline std::vector<nlohmann::json> replay(const std::string& rec, const std::string& args = "",
                                          std::string* output = nullptr) {
  int status = 0;
  const std::string report = rec + "/replay.jsonl";
  const std::string out = cellwatch_cli("replay " + paper_cell() + " " + rec + " " + args + " --report " + report, status);
  EXPECT_EQ(status, 0) << out;
  if (output) *output = out;
  return read_report(report);
}

// Frames first..last of the recording's index list only `sensor` (the others sent nothing).
inline void only_sensor_in_frames(const std::string& rec, const std::string& sensor, int first, int last) {
  std::string index = read_text(rec + "/frames.yaml");
  for (int k = first; k <= last; ++k) {
    const size_t at = index.find("- {frame: " + std::to_string(k) + ",");
    ASSERT_NE(at, std::string::npos) << "frame " << k << " in " << rec << "/frames.yaml";
    index.insert(index.find('}', at), ", sensors: [" + sensor + "]");
  }
  write_text(rec + "/frames.yaml", index);
}

// A valid version-1 .npy file of float32 depth, 4x4 pixels: the wrong size for every sensor.
inline void write_4x4_npy(const std::string& path) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (4, 4), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string bytes = "\x93NUMPY";
  bytes += {'\x01', '\x00', static_cast<char>(header.size()), '\x00'};
  bytes += header + std::string(64, '\0');
  write_text(path, bytes);
}

}  // namespace cellwatch::testing
