#ifndef SEMAP_BENCH_SUPPORT_THESIS_RATIO_H_
#define SEMAP_BENCH_SUPPORT_THESIS_RATIO_H_

#include <benchmark/benchmark.h>

namespace semap {

// Prints the thesis's figure for the same step beside ours: thesis_ms, and ratio = our
// seconds per iteration over the thesis's (below 1 is faster than the thesis's laptop).
inline void ThesisRatio(benchmark::State& state, double thesis_ms) {
  state.counters["thesis_ms"] = thesis_ms;
  state.counters["ratio"] = benchmark::Counter(1e-3 * thesis_ms, benchmark::Counter::kIsIterationInvariantRate |
                                                                      benchmark::Counter::kInvert);
}

}  // namespace semap

#endif  // SEMAP_BENCH_SUPPORT_THESIS_RATIO_H_
