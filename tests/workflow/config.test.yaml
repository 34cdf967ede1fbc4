# Small grids for the real workflow run of tests/workflow/test_run_gas.py (merged over config.yaml).
phi_grids:
  paper: {start: 0.001, stop: 0.6, num: 41}
transitions:
  eps: {start: 0.5, stop: 0.9999, num: 6, spacing: log_d}
  n_scan: 150
