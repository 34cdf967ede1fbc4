"""Mutation harness: would the tests notice a physically wrong one-line edit of a formula?

For every entry of :data:`MUTATIONS` (a single-line edit of a physics module, each one a plausible
slip: a prefactor, a sign, a dropped factor, an off-by-one) the script

1. copies ``src/`` once into a temporary directory (the working tree is never touched),
2. applies the edit to that copy (the text must occur exactly once in the file),
3. runs the listed tests (a fast subset, ``pytest -x``) with ``PYTHONPATH`` pointing at the copy,
   under a timeout,
4. restores the copied file, and
5. reports ``caught`` (a test failed), ``SURVIVED`` (every test passed) or ``timeout``.

The unmutated copy is run first on the union of the tests: a baseline failure aborts the run.

Usage (from the repository root)::

    nice -n 10 python tools/mutate.py              # all mutations, prints a table, exit 1 on a survivor
    python tools/mutate.py --list                  # the list only
    python tools/mutate.py --only stress_tau_120 nu_prefactor

The edits of the original audit (the 1/120 and 1/72 prefactors, the dropped 1/sqrt(1 + gamma^2/3),
the second pressure term's sign beyond the switch, the nu_q prefactor (1+eps)/3 -> (1+eps)/2, the
dropped S_q in Omega_q^2, the off-by-one of the partner-maximum search, the vertex factor A_q) are all
in the list.  The A_q edits run only downstream tests (the granular NEP, phi_c(eps)), not the unit test
of the factor itself.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

STRESS = "tests/gitt/test_stress_integrals.py"
DYN = "tests/mct/test_dynamics.py"
TRANS = "tests/test_transitions.py"
GITT_STRESS = "tests/gitt/test_stress.py"
NEP = "tests/mct/test_glass.py::test_granular_nep_is_the_elastic_kernel_weakened_by_the_vertex_factor"
PHI_C = "tests/mct/test_glass.py::test_hard_sphere_phi_c_and_lambda_standard_grid"
MAXIMUM = "tests/analysis/test_liquid_gas_edges.py"


@dataclass(frozen=True)
class Mutation:
    key: str
    path: str          # relative to src/granflow
    old: str
    new: str
    tests: tuple[str, ...]
    what: str


MUTATIONS = (
    # ---- GITT stress and pressure (gitt/stress.py, gitt/kernel.py)
    Mutation("stress_tau_120", "gitt/stress.py", '"tau_kernel": pre / 120.0 * i1', '"tau_kernel": pre / 60.0 * i1', (STRESS,),
             "tau^K prefactor 1/120 -> 1/60 (audit)"),
    Mutation("stress_tau_120_exact", "gitt/stress.py", '"tau_kernel": pre / 120.0 * sums', '"tau_kernel": pre / 60.0 * sums',
             ("tests/gitt/test_stress_angles.py",), "tau^K prefactor 1/120 -> 1/60 in the exact angular integral"),
    Mutation("stress_p1_72", "gitt/stress.py", '{"shear_vertex": 1.0 / 36.0,', '{"shear_vertex": 1.0 / 18.0,', (STRESS,),
             "trace pressure prefactor 1/72 -> 1/36 (audit; 1/2 times the 1/36 of the table)"),
    Mutation("stress_p1_90", "gitt/stress.py", '"stress_vertex": 1.0 / 90.0}', '"stress_vertex": 1.0 / 45.0}', (STRESS,),
             "alternative trace prefactor 1/(90 pi^2) -> 1/(45 pi^2)"),
    Mutation("stress_p1_half", "gitt/stress.py", "p1 = 0.5 * PRESSURE_TRACE_FACTOR", "p1 = 1.0 * PRESSURE_TRACE_FACTOR", (STRESS,),
             "granular (1+eps)/2 dropped in the trace pressure only"),
    Mutation("stress_p2_24", "gitt/stress.py", "pre / 24.0 * strain", "pre / 12.0 * strain", (STRESS,),
             "second pressure prefactor 1/24 -> 1/12"),
    Mutation("stress_drop_sqrt", "gitt/stress.py", "g = 1.0 / factor", "g = 1.0", (STRESS,),
             "drop 1/sqrt(1 + gamma^2/3) (audit)"),
    Mutation("stress_p2_sign", "gitt/stress.py", "switches.pressure_sign * pre / 24.0 * strain",
             "-switches.pressure_sign * pre / 24.0 * strain",
             (STRESS,), "flip the second pressure term beyond the switch (audit)"),
    Mutation("stress_granular_half", "gitt/stress.py", "pre = (1.0 + eps) * run.gammadot / (np.pi**2 * n)",
             "pre = 2.0 * run.gammadot / (np.pi**2 * n)",
             (STRESS,), "drop the granular factor (1+eps)/2"),
    Mutation("stress_sprime_unadvected", "gitt/stress.py", "q[None, :] * factor[:, None], phi)", "q[None, :] * (0 * factor[:, None] + 1), phi)",
             (STRESS,), "S'(k(t)) -> S'(k)"),
    Mutation("stress_i1_s_power", "gitt/stress.py", "(q**4 * ds / s**2)", "(q**4 * ds / s)", (STRESS,),
             "S(k)^2 -> S(k) in the shear integrand"),
    Mutation("stress_i2_power", "gitt/stress.py", "(q**3 * (s * s - s) / s**2)", "(q**4 * (s * s - s) / s**2)", (STRESS,),
             "k^3 -> k^4 in the second pressure integrand"),
    Mutation("stress_i2_vertex", "gitt/stress.py", "(q**3 * (s * s - s) / s**2)", "(q**3 * (s * s - 1) / s**2)", (STRESS,),
             "S^2 - S -> S^2 - 1 in the second pressure integrand"),
    Mutation("stress_p1_no_strain", "gitt/stress.py", '"pressure_kernel_1": pre * p1 * strain * i1 * g', '"pressure_kernel_1": pre * p1 * i1 * g',
             (STRESS,), "drop the strain gamma of the trace pressure"),
    Mutation("stress_vertex_quiescent", "gitt/stress.py", "ds_t = np.broadcast_to(ds, (t.size, q.size))",
             "ds_t = statics.structure_factor_derivative(q[None, :] * factor[:, None] ** 2, phi)", (STRESS,),
             "stress_vertex = unadvected branch advects S' after all"),
    Mutation("stress_linear_phi", "gitt/stress.py", "phi_t * phi_t if square_first else phi_t", "phi_t", (STRESS,),
             "Phi^2 -> Phi"),
    Mutation("stress_no_advection", "gitt/stress.py", "x = q[k] * f", "x = q[k]", (STRESS,),
             "Phi_{k(t)} -> Phi_k although the switch says advected"),
    Mutation("advection_gamma_c", "gitt/kernel.py", "GAMMA_C_ISOTROPIC = float(np.sqrt(3.0))", "GAMMA_C_ISOTROPIC = float(np.sqrt(2.0))",
             (STRESS,), "isotropic advection <q_x^2> = q^2/3 -> q^2/2"),
    Mutation("tau_enskog_54", "gitt/stress.py", "return 1.25 * np.asarray(pe", "return 1.0 * np.asarray(pe", (GITT_STRESS,),
             "a* = (5/4) Pe -> Pe in tau^E"),
    Mutation("bare_pressure_4", "gitt/stress.py", "return 1.0 + 4.0 * np.asarray(phi", "return 1.0 + 2.0 * np.asarray(phi",
             (GITT_STRESS,), "P0 = 1 + 4 phi chi -> 1 + 2 phi chi"),
    # ---- MCT dynamics (mct/dynamics.py)
    Mutation("nu_prefactor", "mct/dynamics.py", "return (1.0 + eps) / 3.0 * collision_frequency", "return (1.0 + eps) / 2.0 * collision_frequency",
             (DYN,), "nu_q prefactor (1+eps)/3 -> (1+eps)/2 (audit)"),
    Mutation("omega_drop_s", "mct/dynamics.py", "0.5 * (1.0 - eps) * s)", "0.5 * (1.0 - eps))", (DYN,),
             "drop S_q in the (1-eps)/2 S_q term of Omega_q^2 (audit)"),
    Mutation("omega_elastic_s", "mct/dynamics.py", "return q * q / s * (", "return q * q * (", (DYN,),
             "Omega_q^2 without the 1/S_q"),
    Mutation("nu_j2_sign", "mct/dynamics.py", "+ 2.0 * spherical_jn(2, q))", "- 2.0 * spherical_jn(2, q))", (DYN,),
             "1 - j0 + 2 j2 -> 1 - j0 - 2 j2"),
    Mutation("omega_c_24", "mct/dynamics.py", "value = 24.0 * np.asarray(phi", "value = 16.0 * np.asarray(phi", (DYN,),
             "collision frequency 24 phi chi/sqrt(pi) -> 16 phi chi/sqrt(pi)"),
    # ---- granular vertex factor A_q (mct/kernels.py): downstream tests only
    Mutation("vertex_factor_s", "mct/kernels.py", "(1.0 - eps) / (1.0 + eps) * np.asarray(s))", "(1.0 - eps) / (1.0 + eps))",
             (NEP,), "A_q^-1 = 1 + (1-eps)/(1+eps) S_q -> without S_q"),
    Mutation("vertex_factor_ratio", "mct/kernels.py", "(1.0 - eps) / (1.0 + eps) * np.asarray(s))", "(1.0 - eps) / 2.0 * np.asarray(s))",
             (NEP,), "(1-eps)/(1+eps) -> (1-eps)/2 in A_q"),
    Mutation("kernel_prefactor_32", "mct/kernels.py", "self.n * self.s / (32 * np.pi ** 2 * q ** 5)", "self.n * self.s / (16 * np.pi ** 2 * q ** 5)",
             (PHI_C,), "MCT kernel 1/(32 pi^2) -> 1/(16 pi^2) (the restored 1/2)"),
    # ---- statics, contact value, Bagnold balance
    Mutation("sprime_s_power", "mct/statics.py", "return n * dc * s * s", "return n * dc * s", (STRESS, "tests/mct/test_statics.py"),
             "S' = n c' S^2 -> n c' S"),
    Mutation("chi_cs_power", "hard_spheres.py", "return (1.0 - 0.5 * phi) / (1.0 - phi) ** 3", "return (1.0 - 0.5 * phi) / (1.0 - phi) ** 2",
             (DYN,), "Carnahan-Starling chi: (1-phi)^3 -> (1-phi)^2"),
    Mutation("gamma_d_third", "gitt/bagnold.py", "gamma_d = one_minus_eps2(d) / 3.0", "gamma_d = one_minus_eps2(d) / 2.0",
             ("tests/gitt/test_bagnold.py::test_enskog_effect_is_closed_form_and_solves_nothing",),
             "Gamma_d = (1 - eps^2)/3 -> /2 in the Enskog Bagnold point"),
    # ---- transitions (transitions.py)
    Mutation("partner_right_off_by_one", "transitions.py", "right = i + 1 + int(np.argmax(mu[i + 1: hi + 1]))",
             "right = i + 1 + int(np.argmax(mu[i + 1: hi]))", (TRANS,), "partner-maximum search misses its last point (audit)"),
    Mutation("partner_end_off_by_one", "transitions.py", "else len(mu) - 1", "else len(mu) - 2", (TRANS,),
             "the right scan end is never a partner"),
    Mutation("partner_left_off_by_one", "transitions.py", "left = lo + int(np.argmax(mu[lo: i + 1]))",
             "left = lo + 1 + int(np.argmax(mu[lo + 1: i + 1]))", (TRANS,), "the left scan end is never a partner"),
    Mutation("minimum_last_interval", "transitions.py", "idx = np.flatnonzero((slope[:-1] < 0) & (slope[1:] >= 0))",
             "idx = np.flatnonzero((slope[:-2] < 0) & (slope[1:-1] >= 0))", (TRANS,), "a minimum in the last interval is missed"),
    Mutation("minimum_first_interval", "transitions.py", "idx = np.flatnonzero((slope[:-1] < 0) & (slope[1:] >= 0))",
             "idx = 1 + np.flatnonzero((slope[1:-1] < 0) & (slope[2:] >= 0))", (TRANS,), "a minimum in the first interval is missed"),
    # ---- the liquid-gas maximum of the Bagnold mu(phi) (extrema.py)
    Mutation("maximum_last_interval", "extrema.py", "for i in range(1, phi.size - 1) if", "for i in range(1, phi.size - 2) if",
             (MAXIMUM,), "a maximum in the last interval is missed"),
    Mutation("maximum_vertex_sign", "extrema.py", "x = float(np.clip(-b / (2 * a),", "x = float(np.clip(b / (2 * a),",
             (MAXIMUM,), "vertex of the refining parabola at +b/(2a)"),
    Mutation("maximum_stencil_shift", "extrema.py", "values[i - 1:i + 2], 2)", "values[i:i + 3], 2)",
             (MAXIMUM,), "refining parabola through shifted values"),
    Mutation("maximum_nan_kept", "extrema.py", "ok = np.isfinite(values) & np.isfinite(phi)", "ok = np.isfinite(phi)",
             (MAXIMUM,), "NaN points are not skipped"),
    Mutation("maximum_lowest", "extrema.py", "(x, m), i = max(refined,", "(x, m), i = min(refined,",
             (MAXIMUM,), "the lower of two local maxima taken as the transition"),
    Mutation("partner_side", "transitions.py", "side = 1 if mu[right] <= mu[left] else -1", "side = 1 if mu[right] >= mu[left] else -1",
             (TRANS,), "depth measured to the higher instead of the lower bounding maximum"),
)


def _run_tests(src: Path, tests, timeout: float) -> tuple[str, float, str]:
    env = {**os.environ, "PYTHONPATH": str(src), "PYTHONDONTWRITEBYTECODE": "1"}
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", "--no-header", *tests]
    start = time.perf_counter()
    try:
        proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return "timeout", time.perf_counter() - start, ""
    last = (proc.stdout.strip().splitlines() or [""])[-1]
    return ("passed" if proc.returncode == 0 else "failed"), time.perf_counter() - start, last


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--list", action="store_true", help="print the mutations and exit")
    parser.add_argument("--only", nargs="*", help="keys of the mutations to run")
    parser.add_argument("--timeout", type=float, default=300.0, help="seconds per test run")
    args = parser.parse_args(argv)
    chosen = [m for m in MUTATIONS if not args.only or m.key in args.only]
    if args.list:
        for m in chosen:
            print(f"{m.key:28s} {m.path:18s} {m.what}")
        return 0
    with tempfile.TemporaryDirectory(prefix="granflow-mutate-") as tmp:
        src = Path(tmp) / "src"
        shutil.copytree(ROOT / "src", src, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
        probe = subprocess.run([sys.executable, "-c", "import granflow; print(granflow.__file__)"],
                               env={**os.environ, "PYTHONPATH": str(src)}, capture_output=True, text=True)
        if not probe.stdout.strip().startswith(str(src)):
            print(f"granflow is not imported from the copy: {probe.stdout.strip()} {probe.stderr.strip()}")
            return 2
        union = sorted({t for m in chosen for t in m.tests})
        status, secs, last = _run_tests(src, union, 4 * args.timeout)
        print(f"baseline (unmutated copy, {len(union)} test targets): {status} in {secs:.0f} s  {last}", flush=True)
        if status != "passed":
            return 2
        results = []
        start = time.perf_counter()
        for j, m in enumerate(chosen):
            target = src / "granflow" / m.path
            original = target.read_text()
            if original.count(m.old) != 1:
                print(f"{m.key}: the text to mutate occurs {original.count(m.old)} times in {m.path}; fix the list")
                return 2
            target.write_text(original.replace(m.old, m.new))
            try:
                status, secs, last = _run_tests(src, m.tests, args.timeout)
            finally:
                target.write_text(original)
            verdict = {"failed": "caught", "passed": "SURVIVED", "timeout": "timeout"}[status]
            results.append((m, verdict))
            elapsed = time.perf_counter() - start
            print(f"[{j + 1:2d}/{len(chosen)}] {verdict:8s} {m.key:28s} {secs:5.0f} s  {m.what}"
                  f"  (elapsed {elapsed:.0f} s, ETA {elapsed / (j + 1) * (len(chosen) - j - 1):.0f} s)", flush=True)
    caught = sum(v == "caught" for _, v in results)
    survived = [m.key for m, v in results if v == "SURVIVED"]
    timeouts = [m.key for m, v in results if v == "timeout"]
    print(f"\n{caught} caught, {len(survived)} survived, {len(timeouts)} timeout of {len(results)} mutations"
          f" in {time.perf_counter() - start:.0f} s")
    if survived:
        print("survived:", ", ".join(survived))
    if timeouts:
        print("timeout:", ", ".join(timeouts))
    return 1 if survived or timeouts else 0


if __name__ == "__main__":
    sys.exit(main())
