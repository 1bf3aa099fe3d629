# tests of core/fit
