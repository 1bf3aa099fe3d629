# tests of core/readout
