# tests for gyrod_config
