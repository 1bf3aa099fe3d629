# benchmarks for readout
