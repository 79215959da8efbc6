// Compiled once per Highway target (foreach_target.h re-includes this file); the HWY_ONCE part at
// the end holds the target-independent functions.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/simd_targets.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {

std::int64_t CompiledTarget() { return HWY_TARGET; }

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "kernels/simd_targets.h"

namespace cellwatch {

HWY_EXPORT(CompiledTarget);

namespace simd {

std::vector<std::int64_t> available_targets() {
  std::vector<std::int64_t> targets;
  // Lowest bit = best target in Highway's numbering.
  for (std::int64_t bits = hwy::SupportedTargets() & HWY_TARGETS; bits != 0; bits &= bits - 1) {
    targets.push_back(bits & -bits);
  }
  return targets;
}

void force_target(std::int64_t target) { hwy::SetSupportedTargetsForTest(target); }

std::string target_name(std::int64_t target) { return hwy::TargetName(target); }

std::int64_t active_target() { return HWY_DYNAMIC_DISPATCH(CompiledTarget)(); }

}  // namespace simd
}  // namespace cellwatch
#endif  // HWY_ONCE
