# tests for gyrod_daemon
