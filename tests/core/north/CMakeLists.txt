# tests of core/north
