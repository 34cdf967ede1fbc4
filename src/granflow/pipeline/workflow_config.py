"""The workflow config as Snakemake sees it, for code that runs outside Snakemake (the command line).

:func:`load_config` reads the config files with Snakemake's own loader, merges them in order with
Snakemake's ``update_config`` (later files win, as ``--configfile a b``) and validates the result
against ``workflow/schemas/config.schema.yaml`` with ``snakemake.utils.validate``, which also fills
the schema defaults: the same config a rule's script receives.  It refuses what the Snakefile refuses:
a repeated key, a scene (:func:`granflow.pipeline.scenes.load_scenes`) or another section
(:func:`granflow.pipeline.config_checks.check_config`) outside the domain rules.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

__all__ = ["SCHEMA", "load_config", "find_project"]

#: The config schema, relative to the workflow directory.
SCHEMA = "schemas/config.schema.yaml"


def load_config(configfiles: Sequence[str | Path] = ("config.yaml",), workflow_dir: str | Path = "workflow") -> dict:
    """Load, merge and validate workflow config files.

    Parameters
    ----------
    configfiles : sequence of path
        Config files, merged in order.
    workflow_dir : path
        The directory holding ``schemas/config.schema.yaml``.

    Raises
    ------
    ValueError
        If a file repeats a key, or the merged config does not satisfy the schema or the domain rules
        (the message names the offending key).
    """
    from snakemake.common.configfile import load_configfile
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import update_config, validate

    from .config_checks import check_config, check_config_files
    from .scenes import load_scenes

    check_config_files(configfiles)
    config: dict = {}
    for path in configfiles:
        update_config(config, load_configfile(str(path)))
    try:
        validate(config, str(Path(workflow_dir) / SCHEMA), set_default=True)
    except WorkflowError as exc:
        raise ValueError(f"invalid config {', '.join(map(str, configfiles))}: {exc}") from None
    check_config(config, load_scenes(config))
    return config


def find_project(start: str | Path | None = None) -> Path:
    """The project directory a command outside Snakemake works in (``config.yaml``, ``workflow/``, ``results/``).

    The first of ``start`` (default: the current directory) and its parents that holds ``config.yaml``
    and ``workflow/schemas/config.schema.yaml``, else the source checkout granflow is installed from
    (an editable install).

    Raises
    ------
    ValueError
        Naming every place looked at, if none holds the project.
    """
    start = Path(start or Path.cwd()).resolve()
    checkout = Path(__file__).resolve().parents[3]  # src/granflow/pipeline/ -> the checkout
    for candidate in (start, *start.parents, checkout):
        if (candidate / "config.yaml").is_file() and (candidate / "workflow" / SCHEMA).is_file():
            return candidate
    raise ValueError(f"no granflow project (config.yaml and workflow/{SCHEMA}) in {start} or its parents, "
                     f"nor in the checkout granflow runs from ({checkout}); run from the project directory or "
                     "give --config and --workflow-dir")
