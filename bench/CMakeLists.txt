# Google Benchmark micro-benchmarks come with the mapping issue
