# benchmarks (Google Benchmark and pipeline benchmarks): see issue 5
