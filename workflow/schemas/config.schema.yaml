$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  granflow workflow configuration (config.yaml). Science parameters only; defaults are
  filled in by snakemake.utils.validate.
type: object
additionalProperties: false

$defs:
  dem_protocol:
    description: >
      overrides of granflow.dem.protocol.ShearProtocol (kn, steps_per_contact, ...); the box edge is `dem.box`
      (production) and `dem.size_study.boxes`, never a protocol override
    type: object
    additionalProperties: false
    properties:
      kn: {type: number, exclusiveMinimum: 0}
      steps_per_contact: {type: integer, minimum: 10}
      transient_strain: {type: number, exclusiveMinimum: 0}
      sample_strain: {type: number, exclusiveMinimum: 0}
      max_extensions: {type: integer, minimum: 0}
      chunk_strain: {type: number, exclusiveMinimum: 0}
      snapshots_per_chunk: {type: integer, minimum: 1}
      insert_phi: {type: number, exclusiveMinimum: 0, maximum: 0.35}
      compress_time: {type: number, exclusiveMinimum: 0}
      bins: {type: integer, minimum: 2}
      n_blocks: {type: integer, minimum: 4}
      seed: {type: integer, minimum: 1}
      density_tolerance: {type: number, exclusiveMinimum: 0}
      velocity_tolerance: {type: number, exclusiveMinimum: 0}
      start_temperature: {type: number, exclusiveMinimum: 0}
  grid:
    description: >
      A grid: explicit decimal values, {values: [...]}, or {start, stop, num, spacing}
      (spacing linear, log, or log_d = geometric in 1 - value).
    oneOf:
      - type: array
        items: {type: number}
        minItems: 1
      - type: object
        additionalProperties: false
        required: [values]
        properties:
          values: {type: array, items: {type: number}, minItems: 1}
      - type: object
        additionalProperties: false
        required: [start, stop, num]
        properties:
          start: {type: number}
          stop: {type: number}
          num: {type: integer, minimum: 1}
          spacing: {type: string, enum: [linear, log, log_d], description: "default linear"}
  eps_values:
    description: restitution coefficients, 0 <= eps < 1 (eps = 1 only in quiescent MCT scenes)
    type: array
    minItems: 1
    items: {type: number, minimum: 0, maximum: 1}
  convention:
    type: string
    enum: [paper, consistent]
  gas_model:
    type: string
    enum: [dilute_elastic, sheared_enskog, maxwell, bgk]
  scene_model:
    description: a gas model, gitt (sheared granular MCT, paper section III) or mct (quiescent MCT)
    type: string
    enum: [dilute_elastic, sheared_enskog, maxwell, bgk, gitt, mct]
  gitt_accuracy:
    description: >
      GITT numerical knobs, passed to granflow.evaluate / granflow.bagnold: grid (standard = M100 dq0.4,
      coarse = M50 dq0.8, fine, or [M, dq]) and SolverSettings fields; pe_max_rtol is the relative
      tolerance on the Bagnold Pe_max (the solver's own rtol cannot be set for Bagnold runs).
    type: object
    additionalProperties: false
    properties:
      preset:
        type: string
        description: a preset of granflow.presets.PRESETS (or of `presets`); the other keys here override its knobs
      grid:
        oneOf:
          - {type: string, enum: [standard, coarse, fine]}
          - {type: array, items: {type: number}, minItems: 2, maxItems: 2}
      points_per_block: {type: integer, minimum: 16, multipleOf: 4}
      points_per_quality: {type: [number, "null"], exclusiveMinimum: 0, description: "adaptive N per unit sound-mode quality factor (null: fixed N)"}
      min_points_per_block: {type: integer, minimum: 16, multipleOf: 4}
      dense_min_points_per_block: {type: [integer, "null"], minimum: 16, multipleOf: 4, description: "N_min from fine_grid_phi on (null: min_points_per_block)"}
      max_points_per_block: {type: [integer, "null"], minimum: 16, multipleOf: 4, description: "largest adaptive N (null: points_per_block)"}
      fine_grid_phi: {type: [number, "null"], exclusiveMinimum: 0, description: "phi from which GITT solves use (2M, dq/2) (null: never)"}
      first_step_fraction: {type: [number, "null"], exclusiveMinimum: 0, description: "largest h0 times the fastest rate (null: h0 as given)"}
      h0: {type: number, exclusiveMinimum: 0}
      t_max: {type: number, exclusiveMinimum: 0}
      decay_threshold: {type: [number, "null"]}
      sound_fit_step: {type: [number, "null"], exclusiveMinimum: 0, exclusiveMaximum: 3.14159, description: "largest sound frequency times step of the fitted stencil (null: backward stencils)"}
      rtol: {type: number, exclusiveMinimum: 0}
      atol: {type: number, minimum: 0}
      max_iterations: {type: integer, minimum: 1}
      start_points: {type: integer, minimum: 1}
      anderson_depth: {type: integer, minimum: 0}
      plain_iterations: {type: integer, minimum: 0}
      pe_max_rtol: {type: number, exclusiveMinimum: 0}
  gitt_switches:
    description: GITT model choices (granflow.gitt.switches.CHOICES, docs/physics.md §9)
    type: object
    additionalProperties: false
    properties:
      coefficients: {type: string, enum: [fixed, advected]}
      stress_correlator: {type: string, enum: [advected, unadvected]}
      c_advected: {type: string, enum: [exact, interpolated]}
      kappa: {type: number, enum: [1.0, 1.5]}
      pressure_sign: {type: integer, enum: [1, -1]}
      chi: {type: string, enum: [clisby_mccoy, carnahan_starling]}
      memory_kernel: {type: string, enum: [one_time, two_time]}
      gamma_c_kernel: {type: number, exclusiveMinimum: 0, description: "strain scale of q(t) in the kernel (default sqrt 3)"}
      gamma_c_stress: {type: number, exclusiveMinimum: 0, description: "strain scale of q(t) in the stress/pressure integrands"}
      stress_vertex: {type: string, enum: [advected, unadvected]}
      pressure_trace: {type: string, enum: [shear_vertex, stress_vertex]}
      stress_angles: {type: string, enum: [isotropic, exact], description: "angular integral of the stress tensor: isotropic reduction (printed) or exact (docs/liquid_gas.md §2.6)"}

properties:
  preset:
    description: >
      Accuracy preset of the pipeline (granflow.presets.PRESETS: draft, standard, precise, reference,
      or an extra preset of `presets`); default granflow.presets.DEFAULT_PRESET (standard).
    type: string
    default: standard
  models:
    description: gas models whose dataset results/kinetic/<model>.nc is built
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/gas_model"}
    additionalProperties:
      type: [object, "null"]
      additionalProperties: false
      properties:
        eps:
          description: eps values stored in addition to those the scenes need
          type: array
          items: {type: number, minimum: 0, exclusiveMaximum: 1}
          default: []
    default:
      dilute_elastic: {}
      sheared_enskog: {}
      maxwell: {}
      bgk: {}
  conventions:
    description: conventions stored in every model dataset (docs/physics.md §A)
    type: array
    minItems: 1
    uniqueItems: true
    items: {$ref: "#/$defs/convention"}
    default: [paper, consistent]
  phi_grids:
    description: named packing-fraction grids, 0 < phi < 0.64 (docs/domain.md; checked per model of each scene)
    type: object
    required: [paper]
    additionalProperties: {$ref: "#/$defs/grid"}
    default:
      paper: {start: 0.002, stop: 0.6, num: 300}
  transitions:
    description: regime transitions (minima of mu(phi)) written to results/kinetic/transitions.nc
    type: object
    additionalProperties: false
    properties:
      eps: {$ref: "#/$defs/grid", default: {start: 0.5, stop: 0.9999, num: 120, spacing: log_d}}
      phi_range:
        type: array
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.64, description: "0 < phi < 0.64 (random close packing, docs/domain.md)"}
        minItems: 2
        maxItems: 2
        default: [0.001, 0.6]
      n_scan: {type: integer, minimum: 10, description: "points of the scan before Brent refinement (default: the preset's n_scan)"}
      conventions:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/convention"}
        default: [paper, consistent]
    default: {}
  presets:
    description: >
      Extra accuracy presets {name: {knob: value}} with new names (granflow.presets.KNOBS; an entry
      may be partial, completed from the default preset). The built-in presets live in
      granflow.presets.PRESETS only and cannot be redefined here.
    type: object
    additionalProperties:
      type: object
    default: {}
  accuracy:
    description: >
      The accuracy study (granflow.accuracy.STUDY_KEYS: phi, eps, low_pe, effect, reference, repeats, memory,
      knobs; its values are here only), plus parts (knob groups, one job each), presets_compared and gas
      (granflow.accuracy.GAS_KEYS).
    type: object
    default: {}
  gitt:
    description: >
      GITT grids (results/gitt/): one Snakemake job per phi slab, dask over the points inside it.
    type: object
    additionalProperties: false
    properties:
      slab_size: {type: integer, minimum: 1, default: 5, description: phi values per job}
      scheduler:
        type: string
        enum: [synchronous, threads, processes, distributed]
        default: synchronous
        description: >
          dask scheduler inside a slab job (synchronous locally: snakemake -j already fills the cores;
          distributed joins DASK_SCHEDULER_ADDRESS). Not a rule parameter: changing it reruns nothing.
      accuracy: {$ref: "#/$defs/gitt_accuracy", default: {}}
      switches: {$ref: "#/$defs/gitt_switches", default: {}}
    default: {}
  dem:
    description: >
      The DEM ground truth (granflow.dem, docs/dem.md; target `dem`, not in `all`): one LAMMPS job per
      (eps, phi) state, plus the stiffness check at the densest phi.
    type: object
    additionalProperties: false
    properties:
      eps:
        type: array
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        minItems: 1
      phi:
        type: array
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.64}
        minItems: 1
      stiffness_factors:
        type: array
        items: {type: number, exclusiveMinimum: 1}
        minItems: 1
        default: [2.0]
      box: {type: number, minimum: 3, description: production box edge in sigma}
      mpi_min_particles: {type: number, minimum: 1, description: spheres from which a state runs on 2 MPI ranks}
      ranks: {type: integer, minimum: 1, description: MPI ranks of a large state (default 2)}
      extra_phi:
        description: finer phi per eps (keys are eps values) around the extrema of mu(phi), production box only
        type: object
        additionalProperties: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.64}}
      by_eps:
        description: protocol overrides per eps (keys are eps values)
        type: object
        additionalProperties: {$ref: "#/$defs/dem_protocol"}
      size_study:
        type: object
        additionalProperties: false
        required: [eps, boxes]
        properties:
          eps: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          boxes: {type: array, items: {type: number, minimum: 3}, minItems: 2}
          by_box:
            type: object
            additionalProperties: {$ref: "#/$defs/dem_protocol"}
          phi_by_box:
            description: the phi of a box (keys are box edges), default the grid phi
            type: object
            additionalProperties: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.64}, minItems: 1}
      knobs:
        type: object
        additionalProperties: false
        required: [eps, phi, variants]
        properties:
          eps: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          phi: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.64}, minItems: 1}
          variants:
            type: object
            propertyNames: {pattern: "^[a-z]+[0-9.]+$"}
            additionalProperties:
              type: object
              properties:
                kn_factor: {type: number, exclusiveMinimum: 0}
                steps_per_contact: {type: integer, minimum: 10}
      flow_curves:
        description: >
          Driven states below the Bagnold point (granflow.dem.flow_curve, docs/dem.md §13; target `dem_flow`):
          Pe = ratio x the simulated Pe_max of the DEM reference, at the production box.
        type: object
        additionalProperties: false
        required: [eps, phi, ratios]
        properties:
          eps: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1}
          phi: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.64}, minItems: 1}
          ratios: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 1}, minItems: 2}
          settings:
            description: granflow.dem.flow_curve.DrivenSettings fields
            type: object
            additionalProperties: false
            properties:
              damping_collisions: {type: number, exclusiveMinimum: 0}
              transient_collisions: {type: number, exclusiveMinimum: 0}
              sample_collisions: {type: number, exclusiveMinimum: 0}
              chunks: {type: integer, minimum: 100}
              temperature: {type: number, exclusiveMinimum: 0}
          extra_ratios:
            description: >
              ratios run at one (eps, phi) only, besides `ratios` (granflow.dem.study.flow_ratios): eps must be one of
              flow_curves.eps and phi one of flow_curves.phi; the flow-curve file of that eps holds the union of the
              ratios, NaN where a phi has no state
            type: array
            items:
              type: object
              additionalProperties: false
              required: [eps, phi, ratios]
              properties:
                eps: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
                phi: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.64}
                ratios: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 1}, minItems: 1}
          longer_sampling:
            description: >
              flow-curve states sampled longer than settings.sample_collisions (granflow.dem.study.driven_json):
              each entry sets sample_collisions for its ratios at one (eps, phi); the driving check keeps the nominal
            type: array
            items:
              type: object
              additionalProperties: false
              required: [eps, phi, ratios, sample_collisions]
              properties:
                eps: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
                phi: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.64}
                ratios: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 1}, minItems: 1}
                sample_collisions: {type: number, exclusiveMinimum: 0}
          driving_check:
            description: flow-curve states run again with other drag times of the driving (collision times)
            type: object
            additionalProperties: false
            required: [eps, phi, ratios, damping_collisions]
            properties:
              eps: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1}
              phi: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.64}, minItems: 1}
              ratios: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 1}, minItems: 1}
              damping_collisions: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1}
      protocol:
        $ref: "#/$defs/dem_protocol"
        default: {}
    required: [eps, phi]
  liquid_gas:
    description: >
      The liquid-gas study (docs/liquid_gas.md, workflow/rules/liquid_gas.smk): mechanism dataset and the Bagnold
      mu(phi) of every reconstruction (granflow.studies.reconstructions.RECONSTRUCTIONS names).
    type: object
    additionalProperties: false
    properties:
      eps: {$ref: "#/$defs/grid"}
      phi: {$ref: "#/$defs/grid"}
      reconstructions: {type: array, items: {type: string}, minItems: 1}
      stored:
        description: >
          reconstructions whose Bagnold points `all` reads from the versioned src/granflow/data/gitt_reconstructions.nc
          instead of recomputing them (`snakemake -j2 liquid_gas_stored -R reconstructions_stored` recomputes them and rewrites the file)
        type: array
        items: {type: string}
      accuracy: {$ref: "#/$defs/gitt_accuracy", description: "overrides of gitt.accuracy"}
      extra:
        description: extra reconstruction sets (target liquid_gas_<set>), each with its own accuracy overrides
        type: object
        additionalProperties:
          type: object
          additionalProperties: false
          required: [reconstructions]
          properties:
            reconstructions: {type: array, items: {type: string}, minItems: 1}
            accuracy: {$ref: "#/$defs/gitt_accuracy"}
            phi: {$ref: "#/$defs/grid"}
            eps: {$ref: "#/$defs/grid"}
            in_all: {type: boolean, default: false, description: "build the set (and its comparison with the grains) in `all`"}
      flow:
        type: object
        additionalProperties: false
        required: [phi, ratios]
        properties:
          eps: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.85}
          phi: {$ref: "#/$defs/grid"}
          ratios: {$ref: "#/$defs/grid"}
          reconstructions: {type: array, items: {type: string}}
    required: [eps, phi, reconstructions]
  calibration:
    description: >
      The calibration map of GITT against the simulated grains (docs/liquid_gas.md §4.5, workflow/rules/calibration.smk):
      parameters of granflow.studies.calibration.CALIBRATIONS, fitted one at a time at every DEM eps.
    type: object
    additionalProperties: false
    properties:
      names: {type: array, items: {type: string, enum: [phi_mct_scale, cutoff, gamma_c, kappa]}, minItems: 1}
      accuracy: {$ref: "#/$defs/gitt_accuracy", description: "overrides of gitt.accuracy"}
      model_floor: {type: number, exclusiveMinimum: 0, default: 0.05}
  mct:
    description: quiescent MCT correlators results/mct/quiescent_correlators.nc
    type: object
    additionalProperties: false
    properties:
      elastic_d:
        type: number
        exclusiveMinimum: 0
        default: 1.0e-9
        description: d = 1 - eps used for eps = 1 (the MCT model needs d > 0)
      accuracy:
        description: >
          granflow.evaluate("mct") settings overriding granflow.presets.MCT_QUIESCENT (grid,
          SolverSettings fields), or `preset` to start from a preset's knobs instead
        type: object
        additionalProperties: false
        properties:
          preset: {type: string}
          grid:
            oneOf:
              - {type: string, enum: [standard, coarse, fine]}
              - {type: array, items: {type: number}, minItems: 2, maxItems: 2}
          points_per_block: {type: integer, minimum: 16, multipleOf: 4}
          h0: {type: number, exclusiveMinimum: 0}
          t_max: {type: number, exclusiveMinimum: 0}
          decay_threshold: {type: [number, "null"]}
          sound_fit_step: {type: [number, "null"], exclusiveMinimum: 0, exclusiveMaximum: 3.14159}
          rtol: {type: number, exclusiveMinimum: 0}
          atol: {type: number, minimum: 0}
          max_iterations: {type: integer, minimum: 1}
        default: {}
    default: {}
  master_curve:
    description: master-curve analyses (granflow.analysis.master_curve.master_curve_dataset)
    type: object
    additionalProperties: false
    properties:
      threshold: {type: number, exclusiveMinimum: 0, default: 0.05, description: "collapse-metric threshold"}
      fit_range:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        description: "phi range of the global fit (default: refined on the collapsing run)"
    default: {}
  claims:
    description: the claims table results/claims.csv (+ .nc); inputs key -> scene dataset
    type: object
    additionalProperties: false
    properties:
      conventions:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/convention"}
        default: [paper, consistent]
      inputs:
        type: object
        additionalProperties:
          type: object
          additionalProperties: false
          required: [scene]
          properties:
            scene: {type: string}
            effect: {type: string, enum: [full, kernel]}
            eps: {type: number}
            analysis: {type: boolean, description: "the scene's master-curve analysis instead of its dataset"}
      settings:
        type: array
        items: {type: string}
        description: scenes with alternative GITT switches (eps = 0.85 Bagnold) checked by the mu-maximum claim
  scenes:
    description: one figure each, results/figures/<scene>.png and .pdf
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [figure, draw, models, eps]
      properties:
        figure: {type: string, description: "the paper's figure label (or the scene name for new figures)"}
        draw:
          description: >
            the drawing function <module>.<name> = granflow.plotting.<module>.draw_<name> (a new drawing
            function is added to this list)
          type: string
          enum: [gas.curves, gas.curves_marked, gas.regimes, gas.pressure_ratio, gas.convention_audit,
                 gas.regime_map, gitt.correlators, gitt.bagnold, gitt.switch, mct.quiescent_correlators,
                 analysis.master_curve, analysis.toy_model_fit, regime.liquid_gas, regime.recap,
                 regime.regime_map]
        title: {type: string, default: ""}
        models:
          type: array
          minItems: 1
          items: {$ref: "#/$defs/scene_model"}
        variants:
          description: model -> variants drawn (default the model's default variant)
          type: object
          propertyNames: {$ref: "#/$defs/gas_model"}
          additionalProperties: {type: array, items: {type: string}, minItems: 1}
          default: {}
        conventions:
          type: array
          minItems: 1
          items: {$ref: "#/$defs/convention"}
          default: [paper]
        eps: {$ref: "#/$defs/eps_values"}
        phi:
          description: name of a phi_grids entry, or an inline grid
          oneOf:
            - type: string
            - {$ref: "#/$defs/grid"}
          default: paper
        outputs:
          description: variables drawn
          type: array
          minItems: 1
          items: {type: string}
          default: [mu]
        transitions:
          type: boolean
          default: false
          description: >
            draw the transitions: the minima of mu of the listed gas models (results/kinetic/transitions.nc)
            and, in a GITT Bagnold scene, the maxima of mu (results/analysis/transitions_liquid_gas.nc)
        model_datasets: {type: boolean, default: true, description: "whether the figure reads the model datasets"}
        ylabel: {type: string}
        linestyles: {type: array, items: {type: string}, minItems: 1}
        gitt:
          description: what a GITT scene computes (models must hold gitt)
          type: object
          additionalProperties: false
          required: [run]
          properties:
            run:
              type: string
              enum: [bagnold, fixed_pe, flow_curve]
              description: >
                bagnold: Pe_max per (phi, eps, effect); fixed_pe: a (phi, eps, pe) grid; flow_curve:
                mu(Pe = x Pe_max) per phi for the ratios x (figMas99/85)
            effects:
              type: array
              minItems: 1
              items: {type: string, enum: [full, kernel, enskog]}
              default: [full]
              description: >
                stress terms; a Bagnold enskog curve is closed form, drawn from the sheared Enskog
                viscosity (list sheared_enskog in models), and runs no GITT job
            pe: {$ref: "#/$defs/grid", description: "Peclet numbers (fixed_pe)"}
            correlators: {type: boolean, default: false, description: "store phi_q(t, q) (fixed_pe)"}
            ratios: {$ref: "#/$defs/grid", description: "Pe/Pe_max values in (0, 1], ending at 1 (flow_curve)"}
            accuracy: {$ref: "#/$defs/gitt_accuracy", description: "overrides of gitt.accuracy"}
            switches: {$ref: "#/$defs/gitt_switches", description: "overrides of gitt.switches"}
        q: {type: number, exclusiveMinimum: 0, description: "wavenumber of the correlators drawn (nearest grid q)"}
        gas_phi:
          description: phi grid of the gas-model curves of a GITT/MCT scene (name or grid; default paper)
          oneOf:
            - type: string
            - {$ref: "#/$defs/grid"}
        gas_outputs:
          description: sheared Enskog variables drawn for comparison in a GITT scene
          type: array
          items: {type: string}
        analysis:
          type: string
          enum: [master_curve, toy_model_fit]
          description: >
            an analysis result the figure reads (needs a gitt flow_curve request): master_curve =
            results/analysis/master_curve/<dataset>.nc; toy_model_fit = results/analysis/<scene>.nc
        relaxation:
          type: string
          description: "toy_model_fit: the GITT fixed_pe scene with correlators giving Gamma (Wi = Pe/Gamma-bar)"
        fit:
          description: toy_model_fit settings
          type: object
          additionalProperties: false
          properties:
            q: {type: number, exclusiveMinimum: 0, description: "wavenumber of the 1/e relaxation time"}
            liquid_phi_min: {type: number, description: "smallest phi of the liquid Bagnold branch (mu(I) fit)"}
required: [scenes]
