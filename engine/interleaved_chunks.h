// Independent work items run in parallel in interleaved chunks (item i in chunk i % chunks), a few
// chunks per thread of the calling TBB arena so that they balance, each chunk with a scratch of its
// own: which scratch serves which item depends on the items only, not on the threads, so the
// scratch sizes (and with them the allocations) settle as a serial loop's do. Fusion's parts and
// the fragment groups' supersets are split this way.
#pragma once

#include <tbb/task_arena.h>

#include <algorithm>

namespace cellwatch {

inline int interleaved_chunks(int items) {
  constexpr int kChunksPerThread = 4;
  return std::min(items, kChunksPerThread * std::max(1, tbb::this_task_arena::max_concurrency()));
}

}  // namespace cellwatch
