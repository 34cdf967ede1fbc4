# granflow workflow configuration: science parameters only (threads, resources and
# executors belong on the command line or in a profile). Validated against
# workflow/schemas/config.schema.yaml, which documents every key and fills defaults.

# Accuracy preset of the whole pipeline (the one table is granflow.presets.PRESETS: draft ~5 %,
# standard ~1 %, precise ~0.1 %, reference; measured errors in README "Accuracy presets", times in README
# "Timings"). The API and the command line default to the same preset. It sets the GITT numerics and the
# phi scan of the gas transitions; the written scene grids change only where a scene names a preset itself.
preset: standard

# Gas-model datasets results/kinetic/<model>.nc: dims (convention, variant, eps, phi).
# Their eps values are the union of the eps of the scenes using the model (plus `eps` here),
# their phi values the union of those scenes' phi grids.
# (eps 0.7 and 0.9: for the comparisons with the simulated grains at every DEM eps.)
models:
  dilute_elastic: {eps: [0.7, 0.9]}
  sheared_enskog: {eps: [0.7, 0.9]}
  maxwell: {eps: [0.7, 0.9]}
  bgk: {eps: [0.7, 0.9]}

# Conventions stored in every model dataset (docs/physics.md §A).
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
  conventions: [paper, consistent]

# GITT (paper section III): datasets results/gitt/<run>/<effect>_eps<eps>[...].nc derived from the
# GITT scenes below, computed in phi slabs of `slab_size` values (one Snakemake job each, dask over the
# points inside a job) and assembled by phi. `accuracy` and `switches` are the defaults of every GITT
# scene (a scene may override them under its own `gitt:`; its datasets are then named apart) and are
# recorded in the dataset attributes. Keyword names are those of granflow.evaluate("gitt", ...).
gitt:
  # at most 25 phi per job: a job's start-up (imports, I/O) is as long as several Bagnold points
  # (README "Timings"), and a longer slab is a longer continuation chain (fewer solves). On a laptop every
  # dataset of `all` is then one job (its 15 datasets keep two cores busy); on a cluster a smaller value
  # spreads a dataset over more jobs (slabs are balanced: their sizes differ by one at most)
  slab_size: 25
  # dask scheduler inside a job: synchronous (snakemake -j2 already fills both cores), threads,
  # processes, or distributed (joins DASK_SCHEDULER_ADDRESS). Changing it reruns nothing.
  scheduler: synchronous
  # Knob overrides of the pipeline `preset` (top of this file) for every GITT scene, e.g.
  # {points_per_block: 512}; a scene may override knobs or name another preset in its own `accuracy:`.
  # {sound_fit_step: null} falls back to the backward stencils, which leave the dilute gas unresolved
  # (phi < 0.05; what they move there: docs/numerics.md §1.5, §4.1).
  accuracy: {}
  switches:                  # the reproduction defaults (granflow.gitt.switches.CHOICES, default first)
    coefficients: fixed
    stress_correlator: advected
    c_advected: exact
    kappa: 1.0
    pressure_sign: 1
    chi: clisby_mccoy
    memory_kernel: one_time  # two_time: eqmMCT as printed (docs/two_time_kernel.md), ~N/6 x the cost

# The accuracy study (granflow.accuracy; not in `all`: `snakemake -j2 accuracy`): from `reference`, one
# knob at a time at the hard points (the dilutest phi of the scenes, 0.01, and 0.05; the densest phi of
# every scene, 0.3, 0.4, 0.55, 0.58) x eps = 0.85, 0.99, in the Bagnold state and at Pe = low_pe; `parts`
# split the knobs over jobs; `presets_compared` are measured against the reference, with each preset
# shortcut (adaptive N, refined grid in the dense liquid, earlier stop, larger first step; docs/numerics.md
# §4.1) undone in the same run; `gas` is the n_scan study of the gas-model transitions.
accuracy:
  phi: [0.01, 0.05, 0.30, 0.40, 0.55, 0.58]
  eps: [0.85, 0.99]
  low_pe: 1.0e-5
  effect: full
  reference: reference
  repeats: 1         # timed repeats of each evaluation (the median is kept)
  memory: true       # also the tracemalloc peak of one low-Pe solve
  knobs:
    points_per_block: [64, 128, 256]
    grid_m: [50, 100]
    q_cutoff: [48]
    pe_max_rtol: [1.0e-4, 1.0e-2]
    h0: [1.0e-6, 1.0e-5, 1.0e-4, 1.0e-3]
    rtol: [1.0e-6]
    decay_threshold: [1.0e-5, 1.0e-3]
  parts:
    time_grid: [points_per_block, grid_m, q_cutoff, pe_max_rtol]
    tolerances: [h0, rtol, decay_threshold]
  presets_compared:
    - draft
    - standard
    - precise
    # each shortcut undone alone, then all of them (the preset as it was before the shortcuts)
    - standard_fixed_n: {preset: standard, points_per_quality: null}
    - standard_one_grid: {preset: standard, fine_grid_phi: null}
    - standard_late_stop: {preset: standard, decay_threshold: 1.0e-4}
    - standard_small_h0: {preset: standard, h0: 1.0e-5, first_step_fraction: null}
    - standard_before: {preset: standard, points_per_quality: null, fine_grid_phi: null, decay_threshold: 1.0e-4,
                        h0: 1.0e-5, first_step_fraction: null}
    - precise_late_stop: {preset: precise, decay_threshold: 1.0e-6}
  # n_scan values (the largest is the reference), eps grid, conventions, cases ([model, variant]; null: all)
  gas: {n_scan: [40, 75, 150, 300, 600, 1200, 4800], eps: {start: 0.5, stop: 0.9999, num: 40, spacing: log_d},
        conventions: [paper], cases: null, phi_range: [1.0e-3, 0.6], repeats: 3}

# The DEM ground truth (LAMMPS; granflow.dem, docs/dem.md). Not in `all`: `snakemake -j2 dem` (everything, with
# the reference file src/granflow/data/dem_reference.nc that `all` draws) or `snakemake -j2 dem_size`.
# One job per state; a state's protocol is `protocol`, then its eps's `by_eps`, its box's `size_study.by_box`,
# then its variant (docs/dem.md §2, §10: why each value).
dem:
  eps: [0.7, 0.85, 0.9, 0.99]
  phi: [0.05, 0.1, 0.2, 0.23, 0.3, 0.4, 0.43, 0.5, 0.55, 0.58]
  box: 10                # production box edge (the size study shows it converged)
  extra_phi:              # finer phi around the resolved extrema of mu(phi) (docs/dem.md §7)
    0.7: [0.34, 0.37]
    0.85: [0.15, 0.26, 0.46, 0.48]
    0.9: [0.46, 0.48, 0.52]
  stiffness_factors: [2.0]
  mpi_min_particles: 3000  # 2 MPI ranks per state from this many spheres on, else 1
  protocol: {kn: 4.0e+5, transient_strain: 8.0, sample_strain: 24.0, compress_time: 5.0, start_temperature: 0.6}
  by_eps:
    0.99: {transient_strain: 14.0}   # T relaxes over ~1/sqrt(1 - eps^2) times the strain of eps = 0.85
  size_study:
    eps: 0.85
    boxes: [10, 15, 20]
    by_box:                # the same error bars with fewer strain units in larger boxes (N x strain)
      15: {sample_strain: 12.0}
      20: {transient_strain: 6.0, sample_strain: 6.0}
    phi_by_box:            # every box at every phi of the size study (docs/dem.md §9)
      15: [0.05, 0.1, 0.2, 0.23, 0.3, 0.4, 0.43, 0.5, 0.55, 0.58]
      20: [0.05, 0.1, 0.2, 0.23, 0.3, 0.4, 0.43, 0.5, 0.55, 0.58]
  knobs:                   # protocol knobs against error and wall time (gas, dense gas, liquid)
    eps: 0.85
    phi: [0.1, 0.3, 0.55]
    variants: {kn2: {kn_factor: 2.0}, spc25: {steps_per_contact: 25}, spc100: {steps_per_contact: 100}}
  flow_curves:             # below the Bagnold point: driven states at Pe = ratio Pe_max (docs/dem.md §13); `snakemake -j2 dem_flow`
    eps: [0.85, 0.99]
    phi: [0.1, 0.2, 0.3, 0.4, 0.5]
    ratios: [0.3, 0.45, 0.6, 0.75, 0.9, 1.0]
    settings: {damping_collisions: 200, transient_collisions: 40, sample_collisions: 200, chunks: 200}
    # ratios run at one (eps, phi) only, so that each curve has six valid ratios with mu within 5 % from its lowest
    # valid one to 1 (at eps 0.99, phi 0.1 the states at 0.3 and 0.45 are inhomogeneous; at phi 0.2 the one at 0.3 is
    # above 5 % at the 12x cap; docs/dem.md §13)
    extra_ratios:
      - {eps: 0.99, phi: 0.1, ratios: [0.675, 0.825]}
      - {eps: 0.99, phi: 0.2, ratios: [0.525]}
    # the states whose mu error at 200 collision times was above 5 %, sampled (err / 4.5 %)^2 times longer
    # (rounded up, at most 12 times): the error of a mean falls as the square root of the sampled time; the states
    # still above 5 % after that got a further factor from their new error (docs/dem.md §13)
    longer_sampling:
      - {eps: 0.85, phi: 0.1, ratios: [0.45], sample_collisions: 400}
      - {eps: 0.99, phi: 0.2, ratios: [0.3], sample_collisions: 2400}
      - {eps: 0.99, phi: 0.2, ratios: [0.45], sample_collisions: 2000}
      - {eps: 0.99, phi: 0.2, ratios: [0.6], sample_collisions: 700}
      - {eps: 0.99, phi: 0.2, ratios: [0.75], sample_collisions: 400}
      - {eps: 0.99, phi: 0.2, ratios: [0.9], sample_collisions: 600}
      - {eps: 0.99, phi: 0.2, ratios: [1.0], sample_collisions: 800}
      - {eps: 0.99, phi: 0.3, ratios: [0.3], sample_collisions: 2400}
      - {eps: 0.99, phi: 0.3, ratios: [0.45], sample_collisions: 1400}
      - {eps: 0.99, phi: 0.3, ratios: [0.6], sample_collisions: 800}
      - {eps: 0.99, phi: 0.3, ratios: [0.75], sample_collisions: 700}
      - {eps: 0.99, phi: 0.4, ratios: [0.3], sample_collisions: 1100}
      - {eps: 0.99, phi: 0.4, ratios: [0.45, 0.6], sample_collisions: 800}
      - {eps: 0.99, phi: 0.4, ratios: [0.75, 1.0], sample_collisions: 400}
      - {eps: 0.99, phi: 0.5, ratios: [0.3], sample_collisions: 1200}
      - {eps: 0.99, phi: 0.5, ratios: [0.45], sample_collisions: 1600}
      # eps 0.99, phi 0.1 from x = 0.6 and the extra ratios; a new state starts from the mean of its neighbours'
      # errors at 200 collision times (phi 0.2: of 0.45 and 0.6, scaled back from their longer runs)
      - {eps: 0.99, phi: 0.1, ratios: [0.6], sample_collisions: 1600}
      - {eps: 0.99, phi: 0.1, ratios: [0.675], sample_collisions: 1000}
      - {eps: 0.99, phi: 0.1, ratios: [0.75], sample_collisions: 1200}
      - {eps: 0.99, phi: 0.1, ratios: [0.825, 0.9, 1.0], sample_collisions: 600}
      - {eps: 0.99, phi: 0.2, ratios: [0.525], sample_collisions: 1000}
    driving_check: {eps: [0.85, 0.99], phi: [0.2, 0.4, 0.5], ratios: [0.3, 1.0], damping_collisions: [20, 50, 100]}

# The liquid-gas study (docs/liquid_gas.md; rules in workflow/rules/liquid_gas.smk): the mechanism of the GITT
# Bagnold mu (results/gitt/mu_decomposition.nc, figure mu_decomposition) and the Bagnold mu(phi) of every
# reconstruction of granflow.gitt.reconstructions (results/gitt/reconstructions.nc, figure reconstruction_map).
# Accuracy: gitt.accuracy unless `accuracy` is given here. `flow`: figMas85 flow curves and master-curve x0 per
# reconstruction (`snakemake -j2 liquid_gas_flow`, not in `all`).
liquid_gas:
  eps: [0.85, 0.99]
  phi: [0.05, 0.2, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.58]
  reconstructions: [printed, gamma_c_kernel_0.1, gamma_c_stress_0.1, gamma_c_both_0.1, gamma_c_stress_20,
                    pressure_trace, unadvected_integrands, two_time, exact_angles]
  # the readings of the study no reproduction figure draws beside the grains: `all` reads their Bagnold points from
  # the versioned src/granflow/data/gitt_reconstructions.nc when it was computed at this study's settings (else `all`
  # computes them; a test recomputes a point of each against the file), and
  # `snakemake -j2 liquid_gas_stored -R reconstructions_stored` recomputes them (their cost and the reason: docs/liquid_gas.md §5)
  stored: [gamma_c_kernel_0.1, gamma_c_stress_0.1, gamma_c_both_0.1, gamma_c_stress_20, pressure_trace,
           unadvected_integrands, two_time]
  # extra sets (targets liquid_gas_<set>; in `all` only with `in_all: true`). two_time: the two-time kernel runs with N = 64 points
  # per block (it costs ~N/2 one-time solves per solve); this set checks it against printed at the same N.
  extra:
    two_time: {reconstructions: [printed, two_time], accuracy: {points_per_block: 64},
               phi: [0.2, 0.3, 0.4, 0.45, 0.5, 0.55, 0.58]}
    # the exact angular integral of the stress tensor against printed at N = 64 (exact_angles is also in `all` at the
    # standard preset; benchmarks/gitt_exact_angles.py measures its cost against the printed equations)
    angles: {reconstructions: [printed, exact_angles], accuracy: {points_per_block: 64},
             phi: [0.2, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.58]}
    # GITT against the grains at the simulated phi (docs/liquid_gas.md §4.2). `grains` (in `all`): printed and
    # consistent (kappa = 3/2) at the DEM eps the scenes lack (0.85, 0.99: figMu85/99 and their _consistent scenes).
    # `exact` (targets liquid_gas_exact and grains_exact, not in `all`: its cost is in docs/liquid_gas.md §5): the exact
    # angular integral in both conventions at every DEM eps.
    grains: {reconstructions: [printed, consistent], eps: [0.7, 0.9], in_all: true,
             phi: [0.05, 0.1, 0.2, 0.23, 0.3, 0.4, 0.43, 0.5, 0.55, 0.58]}
    exact: {reconstructions: [exact_angles, exact_angles_consistent], eps: [0.7, 0.85, 0.9, 0.99],
            phi: [0.05, 0.1, 0.2, 0.23, 0.3, 0.4, 0.43, 0.5, 0.55, 0.58]}
  flow:
    eps: 0.85
    phi: [0.2, 0.3, 0.4, 0.45, 0.5, 0.55]
    ratios: {start: 1.0e-4, stop: 1.0, num: 7, spacing: log}
    reconstructions: [printed, gamma_c_kernel_0.1, gamma_c_both_0.1, two_time]

# The calibration map of GITT against the simulated grains (docs/liquid_gas.md §4.5; granflow.studies.calibration,
# workflow/rules/calibration.smk): one parameter of granflow.studies.calibration.CALIBRATIONS at a time, fitted at every
# DEM eps, reported and never applied. `snakemake -j2 calibration` (not in `all`) writes the versioned
# src/granflow/data/gitt_calibration.nc; `all` draws calibration_map and the claims rows from that file.
# accuracy: overrides of gitt.accuracy (or `preset: <name>`); model_floor: the relative model error f of the chi^2.
calibration:
  names: [phi_mct_scale, cutoff, gamma_c, kappa]
  accuracy: {preset: standard}
  model_floor: 0.05

# Quiescent MCT correlators results/mct/quiescent_correlators.nc (one job): the union of the MCT
# scenes' (eps, phi); eps = 1 is computed at d = 1 - eps = elastic_d.
mct:
  elastic_d: 1.0e-9
  accuracy: {}   # overrides of granflow.presets.MCT_QUIESCENT (or `preset: <name>` for a preset's knobs)

# Master-curve analyses results/analysis/master_curve/<flow-curve dataset>.nc (figMas99/85): the
# collapse metric is the ln-x weighted RMS of ln(y / y_master); the "good collapse" range is the longest
# run of phi with metric <= threshold (the global master law is refitted on that run until it is stable).
master_curve:
  threshold: 0.05

# The claims table results/claims.csv (+ .nc), granflow.claims: claim input key -> the GITT dataset of a
# scene ({scene, effect, eps}; default its first solved effect and eps) or its master-curve analysis
# (analysis: true); gas keys are the model datasets and transitions.nc. `settings`: scenes with
# alternative GITT switches whose eps = 0.85 Bagnold grid gets the mu-maximum claim (one row each).
claims:
  conventions: [paper, consistent]
  inputs:
    bagnold_full_085: {scene: figMu85}
    bagnold_full_099: {scene: figMu99}
    bagnold_full_gas: {scene: figMuSto, effect: full}
    bagnold_kernel_gas: {scene: figMuSto, effect: kernel}
    master_curve_085: {scene: figMas85, analysis: true}
    master_curve_099: {scene: figMas99, analysis: true}
  settings: [switch_pressure_sign, switch_unadvected, switch_both, figMu85_consistent, figMu85_exact]

# One figure per scene: results/figures/<scene>.png and .pdf, drawn from the netCDF results only by
# the function `draw: <module>.<name>` = granflow.plotting.<module>.draw_<name> (the schema lists them).
scenes:
  figLun1:
    figure: figLun1
    draw: gas.curves
    title: 'Dilute elastic model: friction $\mu(\varphi)$ of the full model, its Boltzmann limit and its virial expansion'
    models: [dilute_elastic]
    variants: {dilute_elastic: [full, boltzmann, virial2]}
    conventions: [paper]
    eps: [0.85]
    phi: paper
    outputs: [mu]
  figLun2:
    figure: figLun2
    draw: gas.regimes
    title: 'Dilute elastic model: the minimum of $\mu(\varphi)$ separates the dilute and the dense gas'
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
    draw: gas.pressure_ratio
    title: 'Sheared Enskog expansion: kinetic and collisional pressure against the bare pressure $P_0$'
    models: [sheared_enskog]
    variants: {sheared_enskog: [kinetic, collisional, total]}
    conventions: [paper]
    eps: [0.85]
    phi: paper
    outputs: [pressure_0, pressure]
  figPS2:
    figure: figPS2
    draw: gas.curves
    title: 'Sheared Enskog expansion: kinetic and collisional shear stress $\tau$'
    models: [sheared_enskog]
    variants: {sheared_enskog: [kinetic, collisional, total]}
    conventions: [paper]
    eps: [0.85]
    phi: paper
    outputs: [tau]
  figMuS1:
    figure: figMuS1
    draw: gas.curves
    title: 'Sheared Enskog expansion: effective friction $\mu(\varphi)$'
    models: [sheared_enskog]
    variants: {sheared_enskog: [total]}
    conventions: [paper]
    eps: [0.85, 0.90]
    phi: paper
    outputs: [mu]
  figMuS2:
    figure: figMuS2
    draw: gas.curves
    title: 'Sheared Enskog expansion: kinetic and collisional parts of the friction $\mu$'
    models: [sheared_enskog]
    variants: {sheared_enskog: [kinetic, collisional, total]}
    conventions: [paper]
    eps: [0.85]
    phi: paper
    outputs: [mu]
  figIMMMu1: &imm_bare
    figure: figIMMMu1
    draw: gas.curves
    title: 'Sheared Enskog expansion vs inelastic Maxwell model (IMM) with the bare pressure'
    models: [sheared_enskog, maxwell]
    variants: {sheared_enskog: [total], maxwell: [bare]}
    conventions: [paper]
    eps: [0.9999]
    phi: paper
    outputs: [mu]
    ylabel: 'effective friction $\mu = \tau/P$'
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
    title: 'Sheared Enskog expansion vs IMM with the pressure expanded in $\varepsilon - 1$'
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
    title: 'Sheared Enskog expansion vs IMM with the pressure expanded to $O(\varphi^4)$'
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
    draw: gas.curves_marked
    title: 'Sheared Enskog expansion vs dilute elastic model: friction and dilute/dense-gas transitions'
    models: [sheared_enskog, dilute_elastic]
    variants: {sheared_enskog: [total], dilute_elastic: [full]}
    conventions: [paper]
    eps: [0.9999]
    phi: paper
    outputs: [mu]
    transitions: true
    ylabel: 'effective friction $\mu = \tau/P$'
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
    draw: gas.convention_audit
    title: 'Paper vs consistent normalisation of the gas models: friction $\mu(\varphi)$ and the ratio of the two'
    models: [dilute_elastic, sheared_enskog, maxwell, bgk]
    conventions: [paper, consistent]
    eps: [0.85, 0.99]
    phi: paper
    outputs: [mu]
  regime_map_gas:
    figure: regime_map_gas
    draw: gas.regime_map
    title: 'Dilute-gas to dense-gas transition: minima of $\mu(\varphi)$ against the inelasticity'
    models: [dilute_elastic, sheared_enskog, maxwell, bgk]
    conventions: [paper, consistent]
    eps: [0.85]
    phi: paper
    outputs: [phi_min]
    transitions: true
    model_datasets: false

  # --- GITT (paper section III) and quiescent MCT -----------------------------------------------
  figPhi:
    figure: figPhi
    draw: gitt.correlators
    title: 'GITT: density correlator $\Phi_q(t)$ at low Pe across the liquid-gas transition'
    models: [gitt]
    gitt: {run: fixed_pe, pe: [2.0e-7], effects: [full], correlators: true}
    eps: [0.85]
    phi: [0.1, 0.3, 0.4, 0.45, 0.5, 0.52, 0.55]
    q: 7.0
    outputs: [phi_q]
  figPhig:
    figure: figPhig
    draw: gitt.correlators
    title: 'GITT: density correlator $\Phi_q(t)$ at low Pe in the gas'
    models: [gitt]
    gitt: {run: fixed_pe, pe: [2.0e-7], effects: [full], correlators: true}
    eps: [0.85]
    phi: [0.01, 0.03, 0.1, 0.2, 0.3]
    q: 7.0
    outputs: [phi_q]
  figMu85: &gitt_mu
    figure: figMu85
    draw: gitt.bagnold
    title: 'GITT: effective friction $\mu(\varphi)$ at the Bagnold point'
    models: [gitt]
    gitt: {run: bagnold, effects: [full]}
    eps: [0.85]
    phi: [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.34, 0.38, 0.42, 0.46, 0.5, 0.54, 0.58]
    outputs: [mu]
  figMu99:
    <<: *gitt_mu
    figure: figMu99
    eps: [0.99]
  # The consistent power balance (docs/physics.md §4.6): the dissipated power density is (3/2) n Gamma_d omega_c T,
  # so tau-bar Pe = (3/2) Gamma_d at the Bagnold point (kappa = 3/2), beside the printed kappa = 1.
  figMu85_consistent:
    <<: *gitt_mu
    figure: figMu85
    title: 'GITT, consistent power balance ($\kappa$ = 3/2): effective friction $\mu(\varphi)$ at the Bagnold point'
    gitt: {run: bagnold, effects: [full], switches: {kappa: 1.5}}
  figMu99_consistent:
    <<: *gitt_mu
    figure: figMu99
    title: 'GITT, consistent power balance ($\kappa$ = 3/2): effective friction $\mu(\varphi)$ at the Bagnold point'
    gitt: {run: bagnold, effects: [full], switches: {kappa: 1.5}}
    eps: [0.99]
  # The exact angular integral of the stress tensor (docs/liquid_gas.md §2.6), beside the printed isotropic reduction.
  figMu85_exact:
    <<: *gitt_mu
    figure: figMu85
    title: 'GITT, exact angular integral of the stress: effective friction $\mu(\varphi)$ at the Bagnold point'
    gitt: {run: bagnold, effects: [full], switches: {stress_angles: exact}}
  figMu99_exact:
    <<: *gitt_mu
    figure: figMu99
    title: 'GITT, exact angular integral of the stress: effective friction $\mu(\varphi)$ at the Bagnold point'
    gitt: {run: bagnold, effects: [full], switches: {stress_angles: exact}}
    eps: [0.99]
  figPeMax85:
    <<: *gitt_mu
    figure: figMu85
    title: 'GITT Bagnold Peclet number $\mathrm{Pe}_{\max}(\varphi)$, printed and consistent power balance, against the grains'
    outputs: [pe_max]
  figPeMax85_consistent:
    <<: *gitt_mu
    figure: figMu85
    title: 'GITT Bagnold Peclet number $\mathrm{Pe}_{\max}(\varphi)$, consistent power balance ($\kappa$ = 3/2), against the grains'
    gitt: {run: bagnold, effects: [full], switches: {kappa: 1.5}}
    outputs: [pe_max]
  figMuSto: &gitt_gas
    figure: figMuSto
    draw: gitt.bagnold
    title: "GITT in the gas: full, kernel-only and Enskog-only friction at the Bagnold point"
    models: [gitt, sheared_enskog]
    gitt: {run: bagnold, effects: [full, kernel, enskog]}
    eps: [0.99]
    phi: [0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2, 0.3, 0.4]
    outputs: [mu]
  figPeSto:
    <<: *gitt_gas
    figure: figPeSto
    title: 'GITT in the gas: Bagnold $\mathrm{Pe}_{\max}$ of the full, kernel-only and Enskog-only equations'
    outputs: [pe_max]
  figPeMath:
    <<: *gitt_gas
    figure: figPeMath
    title: 'GITT vs sheared Enskog expansion: Bagnold $\mathrm{Pe}_{\max}$ in the gas'
    gitt: {run: bagnold, effects: [full, enskog]}
    outputs: [pe_max]
    gas_outputs: [pe_max_1, pe_max_2]
  regime_map_liquid_gas:
    figure: regime_map_liquid_gas
    draw: regime.liquid_gas
    title: 'Liquid-gas transition: maximum of the GITT Bagnold friction $\mu(\varphi)$'
    models: [gitt]
    gitt: {run: bagnold, effects: [full]}
    eps: [0.7, 0.85, 0.95, 0.99]
    phi: {start: 0.30, stop: 0.58, num: 15}
    transitions: true
    outputs: [mu]
  quiescent_correlators:
    figure: quiescent_correlators
    draw: mct.quiescent_correlators
    title: 'Quiescent granular MCT: correlator near the $S(q)$ peak around the glass transition'
    models: [mct]
    eps: [1.0, 0.85]
    phi: [0.50, 0.51, 0.515, 0.52, 0.53]
    q: 7.0
    outputs: [phi_q]

  # --- master curves, time-scale model, synthesis, switch settings ------------------------------
  figMas99: &mas
    figure: figMas99
    draw: analysis.master_curve
    title: 'GITT friction below the Bagnold point: collapse of $\mu/\mu(\mathrm{Pe}_{\max})$ against $\mathrm{Pe}/\mathrm{Pe}_{\max}$'
    models: [gitt]
    gitt: &flow {run: flow_curve, effects: [full], ratios: {start: 1.0e-4, stop: 1.0, num: 11, spacing: log}}
    analysis: master_curve
    eps: [0.99]
    phi: [0.01, 0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4]
    outputs: [y]
  figMas85:
    <<: *mas
    figure: figMas85
    eps: [0.85]
    phi: [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55]
  toy_model_fit:
    figure: toy_model_fit
    draw: analysis.toy_model_fit
    title: 'Time-scale laws fitted to GITT: Padé $\mu(\mathrm{Wi}, I)$ on the flow curves, $\mu(I)$ on the liquid Bagnold branch'
    models: [gitt]
    gitt: *flow
    analysis: toy_model_fit
    relaxation: figPhi        # its fixed-Pe correlators give Gamma (Wi = Pe / Gamma-bar)
    fit: {q: 7.0, liquid_phi_min: 0.42}
    eps: [0.85]
    phi: [0.1, 0.2, 0.3, 0.4, 0.42, 0.45, 0.48, 0.5, 0.52, 0.55, 0.58]
    outputs: [mu]
  figRecap:
    figure: figRecap
    draw: regime.recap
    title: 'Synthesis: friction $\mu(\varphi)$ of the dilute elastic, sheared Enskog and GITT models with the regime transitions'
    models: [dilute_elastic, sheared_enskog, gitt]
    variants: {dilute_elastic: [full], sheared_enskog: [total]}
    gitt: {run: bagnold, effects: [full]}
    conventions: [paper]
    eps: [0.85]
    phi: [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.34, 0.38, 0.42, 0.46, 0.5, 0.54, 0.58]
    transitions: true
    outputs: [mu]
  regime_map:
    figure: regime_map
    draw: regime.regime_map
    title: 'Regime map: dilute/dense-gas (minimum of $\mu$) and liquid-gas (maximum of the GITT $\mu$) transitions'
    models: [dilute_elastic, sheared_enskog, maxwell, bgk, gitt]
    gitt: {run: bagnold, effects: [full]}
    conventions: [paper]
    eps: [0.7, 0.85, 0.95, 0.99]
    phi: {start: 0.30, stop: 0.58, num: 15}
    transitions: true
    model_datasets: false
    outputs: [phi_min]
  switch_pressure_sign: &switch
    figure: switch_pressure_sign
    draw: gitt.switch
    title: 'GITT Bagnold friction with the sign of the kernel pressure $P_2$ flipped'
    models: [gitt]
    gitt: {run: bagnold, effects: [full], switches: {pressure_sign: -1}}
    eps: [0.85]
    phi: [0.3, 0.4, 0.5, 0.55]
    outputs: [mu]
  switch_unadvected:
    <<: *switch
    figure: switch_unadvected
    title: 'GITT Bagnold friction with the unadvected stress correlator'
    gitt: {run: bagnold, effects: [full], switches: {stress_correlator: unadvected}}
  switch_both:
    <<: *switch
    figure: switch_both
    title: 'GITT Bagnold friction with the kernel pressure sign flipped and the unadvected stress correlator'
    gitt: {run: bagnold, effects: [full], switches: {pressure_sign: -1, stress_correlator: unadvected}}
