# Small grids for the real workflow run of tests/workflow/test_run_gas.py (merged over config.yaml).
phi_grids:
  paper: {start: 0.001, stop: 0.6, num: 41}
transitions:
  eps: {start: 0.5, stop: 0.9999, num: 6, spacing: log_d}
  n_scan: 150
# GITT and MCT: coarse wavenumber grid, short blocks, 2-4 phi per dataset, 2 phi per slab job (so the
# assembly of several slabs, correlators included, is exercised).
gitt:
  slab_size: 2
  accuracy: {grid: coarse, points_per_block: 32}
mct:
  accuracy: {grid: coarse, points_per_block: 32}
scenes:
  figPhi: {phi: [0.3, 0.5]}
  figPhig: {phi: [0.1, 0.3]}
  figMu85: {phi: [0.2, 0.4, 0.55]}
  figMu99: {phi: [0.2, 0.4, 0.55]}
  figMu85_consistent: {phi: [0.2, 0.4, 0.55]}
  figMu99_consistent: {phi: [0.2, 0.4, 0.55]}
  figMu85_exact: {phi: [0.2, 0.4, 0.55]}
  figMu99_exact: {phi: [0.2, 0.4, 0.55]}
  figPeMax85: {phi: [0.2, 0.4, 0.55]}
  figPeMax85_consistent: {phi: [0.2, 0.4, 0.55]}
  figMuSto: {phi: [0.05, 0.2]}
  figPeSto: {phi: [0.05, 0.2]}
  figPeMath: {phi: [0.05, 0.2]}
  regime_map_liquid_gas: {eps: [0.85, 0.99], phi: [0.2, 0.4, 0.55]}
  quiescent_correlators: {phi: [0.5, 0.53]}
  figMas99: {phi: [0.1, 0.3], gitt: {ratios: [0.01, 0.1, 1.0]}}
  figMas85: {phi: [0.2, 0.5], gitt: {ratios: [0.01, 0.1, 1.0]}}
  toy_model_fit: {phi: [0.3, 0.5], gitt: {ratios: [0.01, 0.1, 1.0]}}
  figRecap: {phi: [0.2, 0.4, 0.55]}
  regime_map: {eps: [0.85, 0.99], phi: [0.2, 0.4, 0.55]}
  switch_pressure_sign: {phi: [0.3, 0.5]}
  switch_unadvected: {phi: [0.3, 0.5]}
  switch_both: {phi: [0.3, 0.5]}
