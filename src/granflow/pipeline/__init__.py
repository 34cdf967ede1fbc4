"""The workflow's side of granflow: what the Snakemake rules compute, where it goes, which code each job runs.

Cheap to import (pure Python + numpy, no xarray or scipy): every parse of the Snakefile imports it.
:mod:`.slabs` alone imports xarray; only the ``gitt_assemble`` job imports it, never the parse.

* :mod:`.plan` -- :class:`~.plan.Plan`, everything the rules need from the validated config, derived once
  per parse: the scenes, what the model datasets hold, the GITT datasets, the inputs of every figure,
  analysis and of the claims table;
* :mod:`.scenes` -- the scenes of ``config.yaml`` (one figure each);
* :mod:`.gitt_jobs` -- GITT requests, datasets and their phi slabs, the pipeline's preset and settings;
* :mod:`.checks` -- the checks of a scene at parse time (domain, variants, outputs);
* :mod:`.paths` -- the paths of the result files;
* :mod:`.hashes` -- the rerun hash of a job, from the static import closure of the code it runs;
* :mod:`.config_checks` -- the domain rules applied to every other section of the config at parse time;
* :mod:`.versioned` -- the settings a versioned result file was computed at (read at parse time, netCDF4 only);
* :mod:`.workflow_config` -- the config as Snakemake sees it, loaded and validated outside Snakemake (the
  command line);
* :mod:`.slabs` -- assembling a GITT dataset from its phi slabs (the ``gitt_assemble`` job).

The config grids are :mod:`granflow.grids`; the presets :mod:`granflow.presets`.
"""
