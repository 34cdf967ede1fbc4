"""The workflow's side of granflow: what the Snakemake rules compute and which code each job runs.

Cheap to import (pure Python, no xarray or scipy): every parse of the Snakefile imports it.

* :mod:`.hashes` -- the rerun hash of a job, from the static import closure of the code it runs.
"""
