"""xarray's dask lookup deferred (granflow.xarray_dask): a job that reads and selects imports no dask.array, and
dask arrays are still dask arrays to xarray once dask.array is imported.  Each in a fresh interpreter (the lookup
is cached per process)."""

import subprocess
import sys


def _run(code: str) -> str:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-3000:]
    return out.stdout


def test_reading_strings_and_selecting_a_scalar_imports_no_dask_array(tmp_path):
    path = tmp_path / "status.nc"
    code = (
        "import sys\nimport numpy as np\nimport xarray as xr\nfrom granflow import io\n"
        "ds = xr.Dataset({'status': ('phi', np.array(['converged', 'max_iterations'], dtype=object),\n"
        "                            {'long_name': 'solver status'}),\n"
        "                 'mu': ('phi', np.array([0.3, 0.4]), {'units': '1'})}, coords={'phi': [0.1, 0.2]})\n"
        f"io.write_dataset(ds, {str(path)!r}, config={{}}, history='test')\n"
        f"back = io.read_dataset({str(path)!r})\n"
        "print(back['status'].values.tolist(), float(back['mu'].sel(phi=0.2, method='nearest')),\n"
        "      'dask.array' in sys.modules)\n"
    )
    assert _run(code).split() == ["['converged',", "'max_iterations']", "0.4", "False"]


def test_a_dask_array_is_still_one_to_xarray_once_dask_array_is_imported():
    code = (
        "import granflow.io\nimport xarray as xr\nimport dask.array as da\n"
        "from xarray.namedarray.pycompat import array_type\n"
        "from xarray.namedarray.utils import is_duck_dask_array\n"
        "x = xr.DataArray(da.ones(4, chunks=2), dims='phi')\n"
        "y = xr.DataArray([1.0, 2.0, 3.0, 4.0], dims='phi').chunk(2)\n"
        "print(array_type('dask') == (da.Array,), is_duck_dask_array(x.data), x.chunks, isinstance(y.data, da.Array),\n"
        "      float((x + y).sum().compute()))\n"
    )
    assert _run(code).split() == ["True", "True", "((2,", "2),)", "True", "14.0"]
