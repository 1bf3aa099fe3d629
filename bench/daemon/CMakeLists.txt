# benchmarks for daemon
