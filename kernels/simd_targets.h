// Which SIMD instruction sets the image kernels were compiled for, and a switch to force one of
// them. The kernels dispatch at run time (Google Highway) to the best target the CPU supports;
// tests and benchmarks use force_target() to run every compiled target in one process.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cellwatch::simd {

// Targets (Highway target bits) compiled into cellwatch_kernels that this CPU runs, best first.
// Call while no target is forced (a forced target hides the others).
std::vector<std::int64_t> available_targets();

// Makes every image kernel dispatch to `target` (one of available_targets()); 0 restores the
// automatic choice. Process-wide and not thread-safe: for tests and benchmarks only.
void force_target(std::int64_t target);

// Human-readable name of a target bit, e.g. "AVX3", "AVX2", "SCALAR".
std::string target_name(std::int64_t target);

// The target the kernels dispatch to right now (proves that force_target() took effect).
std::int64_t active_target();

}  // namespace cellwatch::simd
