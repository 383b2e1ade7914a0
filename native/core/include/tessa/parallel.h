// The thread count of an operation.
//
// Operations take `threads` in their options (0: all cores) and run their parallel loops inside
// with_threads, so that a caller can bound Tessa's share of the machine. Parallel loops write
// per-element results and reduce in a fixed order, so results do not depend on scheduling.
#pragma once

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include "tessa/progress.h"

namespace tessa {

template <class Function>
auto with_threads(int threads, Function&& function) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  return arena.execute(std::forward<Function>(function));
}

// body(i) for every i in [0, n), in parallel, in runs of a few million with a report between two
// runs (from `from` to `to` of the current phase), so that a loop over tens of millions of cells
// keeps the progress moving; each thread's share checks for cancellation.
template <class Body>
void parallel_for_reporting(int n, Progress& progress, double from, double to, Body&& body) {
  constexpr int kRun = 1 << 22;
  for (int begin = 0; begin < n; begin += kRun) {
    const int end = std::min(n, begin + kRun);
    tbb::parallel_for(tbb::blocked_range<int>(begin, end, 1 << 14), [&](const tbb::blocked_range<int>& range) {
      progress.check();
      for (int i = range.begin(); i < range.end(); ++i) body(i);
    });
    progress.report(from + (to - from) * double(end) / double(n));
  }
}

}  // namespace tessa
