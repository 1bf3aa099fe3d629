# benchmarks for capture
