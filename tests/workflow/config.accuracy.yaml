# A tiny accuracy study for the real run of tests/workflow/test_accuracy_rule.py (seconds, not minutes).
presets:
  tiny_reference: {grid_m: 30, grid_dq: 1.3333333333333333, points_per_block: 64, h0: 1.0e-6, decay_threshold: 1.0e-6,
                   pe_max_rtol: 1.0e-6}
  tiny: {grid_m: 30, grid_dq: 1.3333333333333333, points_per_block: 32, h0: 1.0e-6, decay_threshold: 1.0e-6,
         pe_max_rtol: 1.0e-3}
accuracy:
  phi: [0.40]
  eps: [0.85]
  low_pe: 1.0e-5
  reference: tiny_reference
  knobs:
    points_per_block: [16]
    pe_max_rtol: [1.0e-2]
  parts:
    time_grid: [points_per_block]
    tolerances: [pe_max_rtol]
  presets_compared: [tiny]
  gas:
    n_scan: [40, 150]
    eps: {start: 0.8, stop: 0.99, num: 3}
    cases: [[dilute_elastic, full]]
    repeats: 1
