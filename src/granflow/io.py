"""Dataset storage: atomic netCDF writes with provenance, and the matching reader.

Every result file of the pipeline goes through :func:`write_dataset`, which
attaches CF-style global attributes (``Conventions``, ``title``, ``source``,
``history``, ``references``) and provenance (``config_sha256``,
``config_yaml``, ``git_commit``, ``software_versions``, ``creation_time``),
encodes coordinates without ``_FillValue`` and writes to a temporary file in
the destination directory before renaming it into place, so a reader never
sees a half-written file; the file gets the permissions of the umask
(``0666 & ~umask``), as files written by any other tool; every float variable carries a Fletcher-32
checksum per chunk.  :func:`read_dataset` loads a file fully into memory and closes it (safe before a
rerun overwrites it), and refuses a corrupt or truncated one by name (:class:`CorruptResultError`);
:func:`check_inputs` does so for the inputs of a job before it starts, moving a corrupt file aside so that
the next run rebuilds it.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import platform
import subprocess
import tempfile
from importlib import metadata
from pathlib import Path

import xarray as xr
import yaml

from .xarray_dask import defer as _defer_dask

__all__ = [
    "ENGINE",
    "PAPER_REFERENCE",
    "config_sha256",
    "canonical_json",
    "git_commit",
    "software_versions",
    "provenance_attrs",
    "write_dataset",
    "read_dataset",
    "check_inputs",
    "CorruptResultError",
]

_defer_dask()  # reading a file does not import dask.array (granflow.xarray_dask)

#: The one netCDF engine used for reading and writing (docs/pipeline.md §2).
ENGINE = "netcdf4"

PAPER_REFERENCE = (
    "O. Coquand, The Liquid-Gas Transition in Granular Matter: a Question of Effective Friction?, "
    "arXiv:2408.17353"
)

_VERSIONED = ("numpy", "scipy", "xarray", "netCDF4", "dask", "snakemake", "matplotlib", "granflow")


def canonical_json(obj) -> str:
    """Serialise ``obj`` as canonical JSON (sorted keys, no whitespace, numpy scalars as floats)."""

    def default(value):
        if hasattr(value, "tolist"):
            return value.tolist()
        raise TypeError(f"cannot serialise {type(value).__name__} in a config slice")

    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=default)


def config_sha256(config) -> str:
    """SHA-256 hex digest of the canonical JSON of a config slice."""
    return hashlib.sha256(canonical_json(config).encode("utf-8")).hexdigest()


def git_commit(path: str | os.PathLike | None = None) -> str:
    """The commit hash of the git checkout holding ``path`` (default: this package), or ``"unknown"``.

    A ``-dirty`` suffix marks uncommitted changes to tracked files.
    """
    where = Path(path) if path is not None else Path(__file__).resolve().parent
    if where.is_file():
        where = where.parent
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=where, capture_output=True, text=True, timeout=10, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=where, capture_output=True, text=True, timeout=10, check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return f"{commit}-dirty" if dirty else (commit or "unknown")


def software_versions() -> dict[str, str]:
    """Versions of python and of the scientific stack the results depend on."""
    versions = {"python": platform.python_version()}
    for name in _VERSIONED:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def provenance_attrs(config=None, *, title: str = "granflow result", history: str | None = None) -> dict[str, str]:
    """Global attributes for a result file.

    Parameters
    ----------
    config : mapping, optional
        The slice of the workflow configuration that determines the file;
        stored as YAML (``config_yaml``) and hashed (``config_sha256``).
    title : str
        Short description of the file's content.
    history : str, optional
        What produced the file; a time-stamped line is prepended.

    Returns
    -------
    dict of str
        Attribute values are all strings (netCDF accepts no dicts or None).
    """
    config = {} if config is None else config
    now = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
    versions = software_versions()
    return {
        "Conventions": "CF-1.13",
        "title": title,
        "source": f"granflow {versions['granflow']}",
        "history": f"{now}: {history or 'written by granflow.io.write_dataset'}",
        "references": PAPER_REFERENCE,
        "config_sha256": config_sha256(config),
        "config_yaml": yaml.safe_dump(json.loads(canonical_json(config)), sort_keys=True),
        "git_commit": git_commit(),
        "software_versions": json.dumps(versions, sort_keys=True),
        "creation_time": now,
    }


def _umask() -> int:
    """The process umask (read by setting and restoring it)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _encoding(ds: xr.Dataset) -> dict[str, dict]:
    encoding: dict[str, dict] = {}
    for name, var in ds.variables.items():
        if name in ds.coords:
            encoding[name] = {"_FillValue": None}
        elif var.dtype.kind == "f":  # fletcher32: a checksum per chunk, so a flipped byte fails the read
            encoding[name] = {"zlib": True, "complevel": 4, "shuffle": True, "fletcher32": True}
    return encoding


def write_dataset(ds: xr.Dataset, path, config=None, *, title: str | None = None, history: str | None = None) -> Path:
    """Write ``ds`` to netCDF at ``path`` atomically, with provenance attributes.

    Parameters
    ----------
    ds : xarray.Dataset
        In-memory dataset (it is not modified; a copy gets the attributes).
    path : str or path-like
        Destination; parent directories are created.
    config : mapping, optional
        Config slice recorded in ``config_yaml`` / ``config_sha256``.
    title, history : str, optional
        Override the ``title`` (default: the dataset's own ``title`` attribute
        or ``"granflow result"``) and describe the producing step.

    Returns
    -------
    pathlib.Path
        The written path.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    out = ds.drop_encoding() if hasattr(ds, "drop_encoding") else ds.copy()
    out = out.copy()
    out.attrs = {**{k: v for k, v in ds.attrs.items() if v is not None},
                 **provenance_attrs(config, title=title or str(ds.attrs.get("title", "granflow result")),
                                    history=history)}
    out.attrs = {k: (json.dumps(v) if isinstance(v, (dict, bool)) else v) for k, v in out.attrs.items()}
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_umask())  # mkstemp creates 0600; a result file is shared like any other
    try:
        out.to_netcdf(tmp, engine=ENGINE, encoding=_encoding(out))
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


class CorruptResultError(ValueError):
    """A result file that cannot be read whole: truncated, overwritten or not netCDF at all."""


def read_dataset(path) -> xr.Dataset:
    """Load a result file fully into memory (the file is closed on return).

    Raises
    ------
    FileNotFoundError
        If there is no such file.
    CorruptResultError
        If the file is not a readable netCDF file (truncated, random bytes, a failed chunk checksum); the
        message names the file and how to rebuild it.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(2, "No such result file", str(path))
    try:
        return xr.load_dataset(path, engine=ENGINE)
    except (OSError, RuntimeError, ValueError, KeyError, AttributeError, IndexError) as exc:
        raise CorruptResultError(f"result file {path} is corrupt or truncated ({type(exc).__name__}: {exc}); delete it "
                                 f"and rebuild it with `snakemake {path}`") from None


def check_inputs(paths, quarantine: bool = True) -> None:
    """Read every netCDF file of ``paths`` whole at the start of the job that consumes them.

    A file that cannot be read (:class:`CorruptResultError`) is moved aside to ``<file>.corrupt``
    (``quarantine``), so that the next ``snakemake`` run finds it missing and rebuilds it; the error names
    the file, where it went and the command that rebuilds it.
    """
    for path in paths:
        path = Path(path)
        if path.suffix != ".nc":
            continue
        try:
            read_dataset(path)
        except CorruptResultError as exc:
            if not quarantine:
                raise
            aside = path.with_name(path.name + ".corrupt")
            os.replace(path, aside)
            raise CorruptResultError(f"input {path} is corrupt or truncated, detected before the job used it; it was "
                                     f"moved to {aside}, so running `snakemake {path}` (or the same snakemake command "
                                     f"again) rebuilds it. {str(exc).split('; delete it')[0]}") from None
