# tests for gyrod_capture
