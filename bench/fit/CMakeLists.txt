# benchmarks for fit
