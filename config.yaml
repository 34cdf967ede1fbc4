# granflow workflow configuration: science parameters only (threads, resources and
# executors belong on the command line or in a profile). Validated against
# workflow/schemas/config.schema.yaml, which documents every key and fills defaults.

# Gas-model datasets results/kinetic/<model>.nc: dims (convention, variant, eps, phi).
# Their eps values are the union of the eps of the scenes using the model (plus `eps` here),
# their phi values the union of those scenes' phi grids.
models:
  dilute_elastic: {}
  sheared_enskog: {}
  maxwell: {}
  bgk: {}

# Conventions stored in every model dataset (physics.md A).
conventions: [paper, consistent]

# Named packing-fraction grids (the paper plots phi in [0, 0.6]).
phi_grids:
  paper: {start: 0.002, stop: 0.6, num: 300}

# Minima of mu(phi) (dilute gas -> dense gas) for every gas model, variant and convention:
# results/kinetic/transitions.nc. The eps grid is dense towards the elastic limit; the eps of
# every scene with transition markers is added to it.
transitions:
  eps: {start: 0.5, stop: 0.9999, num: 120, spacing: log_d}
  phi_range: [0.001, 0.6]
  n_scan: 1200
  conventions: [paper, consistent]

# One figure per scene: results/figures/<scene>.png and .pdf, drawn by
# workflow/scripts/fig_<scene>.py from the netCDF results only.
scenes:
  figLun1:
    figure: figLun1
    title: "Dilute elastic model: full, Boltzmann limit and virial expansion"
    models: [dilute_elastic]
    variants: {dilute_elastic: [full, boltzmann, virial2]}
    conventions: [paper]
    eps: [0.85]
    phi: paper
    outputs: [mu]
  figLun2:
    figure: figLun2
    title: "Dilute elastic model: dilute-gas and dense-gas regimes"
    models: [dilute_elastic]
    variants: {dilute_elastic: [full, virial2]}
    conventions: [paper]
    eps: [0.85]
    phi: paper
    outputs: [mu]
    transitions: true
    linestyles: ["-", "--"]
  figPS1:
    figure: figPS1
    title: "Sheared Enskog expansion: pressure"
    models: [sheared_enskog]
    variants: {sheared_enskog: [kinetic, collisional, total]}
    conventions: [paper]
    eps: [0.85]
    phi: paper
    outputs: [pressure_0, pressure]
    ylabel: "reduced pressure P / (n T)"
  figPS2:
    figure: figPS2
    title: "Sheared Enskog expansion: shear stress"
    models: [sheared_enskog]
    variants: {sheared_enskog: [kinetic, collisional, total]}
    conventions: [paper]
    eps: [0.85]
    phi: paper
    outputs: [tau]
  figMuS1:
    figure: figMuS1
    title: "Sheared Enskog expansion: effective friction coefficient"
    models: [sheared_enskog]
    variants: {sheared_enskog: [total]}
    conventions: [paper]
    eps: [0.85, 0.90]
    phi: paper
    outputs: [mu]
  figMuS2:
    figure: figMuS2
    title: "Sheared Enskog expansion: kinetic and collisional friction"
    models: [sheared_enskog]
    variants: {sheared_enskog: [kinetic, collisional, total]}
    conventions: [paper]
    eps: [0.85]
    phi: paper
    outputs: [mu]
  figIMMMu1: &imm_bare
    figure: figIMMMu1
    title: "Sheared Enskog expansion vs inelastic Maxwell model (bare pressure)"
    models: [sheared_enskog, maxwell]
    variants: {sheared_enskog: [total], maxwell: [bare]}
    conventions: [paper]
    eps: [0.9999]
    phi: paper
    outputs: [mu]
    ylabel: "effective friction coefficient mu = tau / P"
  figIMMMu2:
    <<: *imm_bare
    figure: figIMMMu2
    eps: [0.99]
  figIMMMu3:
    <<: *imm_bare
    figure: figIMMMu3
    eps: [0.85]
  figIMMMue1: &imm_eps
    <<: *imm_bare
    figure: figIMMMue1
    title: "Sheared Enskog expansion vs IMM (pressure expanded in eps - 1)"
    variants: {sheared_enskog: [total], maxwell: [eps_expanded]}
    eps: [0.9999]
  figIMMMue2:
    <<: *imm_eps
    figure: figIMMMue2
    eps: [0.99]
  figIMMMue3:
    <<: *imm_eps
    figure: figIMMMue3
    eps: [0.85]
  figIMMMuv1: &imm_virial
    <<: *imm_bare
    figure: figIMMMuv1
    title: "Sheared Enskog expansion vs IMM (pressure expanded to O(phi^4))"
    variants: {sheared_enskog: [total], maxwell: [virial]}
    eps: [0.9999]
  figIMMMuv2:
    <<: *imm_virial
    figure: figIMMMuv2
    eps: [0.99]
  figIMMMuv3:
    <<: *imm_virial
    figure: figIMMMuv3
    eps: [0.85]
  figMuMu1: &mumu
    figure: figMuMu1
    title: "Sheared Enskog expansion vs dilute elastic model"
    models: [sheared_enskog, dilute_elastic]
    variants: {sheared_enskog: [total], dilute_elastic: [full]}
    conventions: [paper]
    eps: [0.9999]
    phi: paper
    outputs: [mu]
    transitions: true
    ylabel: "effective friction coefficient mu = tau / P"
  figMuMu2:
    <<: *mumu
    figure: figMuMu2
    eps: [0.99]
  figMuMu3:
    <<: *mumu
    figure: figMuMu3
    eps: [0.85]
  audit_conventions:
    figure: audit_conventions
    title: "Paper vs consistent normalisation of the gas models"
    models: [dilute_elastic, sheared_enskog, maxwell, bgk]
    conventions: [paper, consistent]
    eps: [0.85, 0.99]
    phi: paper
    outputs: [mu]
  regime_map_gas:
    figure: regime_map_gas
    title: "Dilute-gas to dense-gas transition: minimum of mu(phi)"
    models: [dilute_elastic, sheared_enskog, maxwell, bgk]
    conventions: [paper, consistent]
    eps: [0.85]
    phi: paper
    outputs: [phi_min]
    transitions: true
    model_datasets: false
