#include "tests/fuzz/fuzz_support.h"

#include <unistd.h>

#include <bit>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

#include "engine/cycle_report.h"

namespace cellwatch::fuzz {

namespace fs = std::filesystem;

namespace {
struct ScratchDir {
  std::string path;
  ScratchDir() {
    const char* tmp = std::getenv("TMPDIR");
    path = (fs::path(tmp && *tmp ? tmp : "/tmp") / ("cellwatch-fuzz-" + std::to_string(::getpid()))).string();
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};
}  // namespace

const std::string& scratch_dir() {
  static const ScratchDir dir;
  return dir.path;
}

std::string write_scratch(const std::string& name, std::string_view bytes) {
  const fs::path p = fs::path(scratch_dir()) / name;
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return p.string();
}

std::string source_dir() {
  const char* env = std::getenv("CELLWATCH_SOURCE_DIR");
  return env && *env ? env : CELLWATCH_SOURCE_DIR_DEFAULT;
}

void check_report(const CycleReport& r) {
  if (r.safe != (r.reason == UnsafeReason::none)) __builtin_trap();
  if (r.safe && (r.collision || !(r.min_distance >= 0) || !r.reason_text.empty())) __builtin_trap();
  if (!r.safe && (r.reason_text.empty() || r.velocity_scale != 0)) __builtin_trap();
  if (!(r.velocity_scale >= 0 && r.velocity_scale <= 1)) __builtin_trap();
}

uint8_t InputReader::byte() { return empty() ? 0 : data_[pos_++]; }

uint32_t InputReader::u32() {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(byte()) << (8 * i);
  return v;
}

float InputReader::special_float(float lo, float hi) {
  using L = std::numeric_limits<float>;
  const uint8_t kind = byte();
  switch (kind % 16) {
    case 0: return L::quiet_NaN();
    case 1: return L::infinity();
    case 2: return -L::infinity();
    case 3: return -static_cast<float>(u32() % 10000) * 1e-3f;
    case 4: return L::denorm_min() * static_cast<float>(1 + u32() % 1000);
    case 5: return (kind & 16) ? L::max() : 1e30f;
    case 6: return 0.0f;
    case 7: return -0.0f;
    case 8: return lo;
    case 9: return hi;
    case 10: return std::bit_cast<float>(u32());
    case 11: return -std::bit_cast<float>(u32() | 0x80000000u);  // a positive raw float
    default: return lo + (hi - lo) * static_cast<float>(u32() % 65536) / 65535.0f;
  }
}

double InputReader::special_double(double lo, double hi) {
  using L = std::numeric_limits<double>;
  const uint8_t kind = byte();
  switch (kind % 16) {
    case 0: return L::quiet_NaN();
    case 1: return L::infinity();
    case 2: return -L::infinity();
    case 3: return -static_cast<double>(u32()) * 1e-6;
    case 4: return L::denorm_min() * static_cast<double>(1 + u32() % 1000);
    case 5: return (kind & 16) ? L::max() : 1e300;
    case 6: return 0.0;
    case 7: return -1e300;
    case 8: return lo;
    case 9: return hi;
    case 10: return std::bit_cast<double>((static_cast<uint64_t>(u32()) << 32) | u32());
    default: return lo + (hi - lo) * static_cast<double>(u32()) / 4294967295.0;
  }
}

}  // namespace cellwatch::fuzz
