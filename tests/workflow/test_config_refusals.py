"""Adversarial configs: ``snakemake -n`` refuses each broken config before any job runs, naming the key
and the value (schema validation, or the scene parser :func:`granflow.pipeline.scenes.load_scenes` /
:func:`granflow.pipeline.checks.check_scene` / :attr:`granflow.pipeline.plan.Plan.claims_inputs`)."""

import pytest

from .conftest import run_snakemake

pytestmark = pytest.mark.workflow

#: (case, config merged over config.yaml, strings the error must contain: the key and the value)
BROKEN = [
    ("variant typo", "scenes:\n  figMuS2:\n    variants: {sheared_enskog: [totl]}\n",
     ["figMuS2", "variants.sheared_enskog", "totl"]),
    ("output typo", "scenes:\n  figMuS1:\n    outputs: [muu]\n", ["figMuS1", "outputs", "muu"]),
    ("gas-output typo", "scenes:\n  figPeSto:\n    gas_outputs: [pe_max_3]\n", ["figPeSto", "gas_outputs", "pe_max_3"]),
    ("named phi grid past random close packing", "phi_grids:\n  paper: [0.1, 0.3, 0.9]\n",
     ["phi", "0.9", "0.64"]),
    ("GITT phi past random close packing", "scenes:\n  figMu85:\n    phi: [0.3, 0.7]\n",
     ["figMu85", "phi = [0.7]", "gitt", "extrapolate"]),
    ("phi = 0", "scenes:\n  figMuS1:\n    phi: [0.0, 0.3]\n", ["figMuS1", "phi = [0.0]"]),
    ("negative Pe", "scenes:\n  figPhi:\n    gitt: {run: fixed_pe, pe: [-1.0e-3], correlators: true}\n",
     ["figPhi", "gitt.pe", "-0.001"]),
    ("NaN Pe", "scenes:\n  figPhi:\n    gitt: {run: fixed_pe, pe: [.nan], correlators: true}\n",
     ["figPhi", "pe", "nan"]),
    ("claims input naming a missing scene", "claims:\n  inputs:\n    mu85: {scene: figMu8}\n",
     ["claims input mu85", "figMu8"]),
    ("claims setting naming a missing scene", "claims:\n  settings: [switch_nope]\n", ["switch_nope"]),
    ("flow-curve ratios not ending at 1", "scenes:\n  figMas99:\n    gitt: {ratios: [0.01, 0.5]}\n",
     ["figMas99", "ratios", "0.5"]),
    ("kappa out of its choices", "gitt:\n  switches: {kappa: 2.0}\n", ["kappa", "2.0"]),
    ("pressure_sign as a float", "gitt:\n  switches: {pressure_sign: 1.0}\n", ["pressure_sign", "1.0", "float"]),
    ("points per block not a multiple of 4", "gitt:\n  accuracy: {points_per_block: 18}\n", ["points_per_block", "18"]),
    ("transition scan past random close packing", "transitions:\n  phi_range: [0.001, 0.9]\n", ["phi_range", "0.9"]),
    # one per section checked by granflow.pipeline.config_checks (the in-process matrix: tests/test_adversarial_matrix.py)
    ("liquid_gas phi past random close packing", "liquid_gas:\n  phi: [0.3, 0.7]\n", ["liquid_gas.phi", "0.7"]),
    ("transitions eps past 1", "transitions:\n  eps: {start: 0.5, stop: 1.5, num: 5}\n", ["transitions.eps", "1.5"]),
    ("accuracy phi past random close packing", "accuracy:\n  phi: [0.9]\n", ["accuracy.phi", "0.9"]),
    ("mct elastic_d 5", "mct:\n  elastic_d: 5\n", ["mct.elastic_d", "5"]),
    ("dem soft spheres", "dem:\n  protocol: {kn: 10}\n", ["dem.protocol", "kn = 10"]),
    ("gitt h0 above t_max", "gitt:\n  accuracy: {h0: 1.0e+11}\n", ["h0 = 1e+11", "t_max"]),
    ("models eps past 1", "models:\n  maxwell: {eps: [0.5, 1.2]}\n", ["eps", "1.2"]),
    ("presets: an extra preset with h0 above t_max", "presets:\n  mine: {h0: 1.0e+11}\n", ["presets.mine", "h0"]),
    ("a scene given twice", "scenes:\n  figMuS1: {eps: [0.85]}\n  figMuS1: {eps: [0.9]}\n",
     ["duplicate key 'figMuS1'", "line 3"]),
]


@pytest.mark.parametrize("case, text, expected", BROKEN, ids=[c[0] for c in BROKEN])
def test_dry_run_refuses_a_broken_config(tmp_path, case, text, expected):
    bad = tmp_path / "broken.yaml"
    bad.write_text(text)
    result = run_snakemake(tmp_path / "run", "-n", configfiles=[bad], timeout=300)
    out = result.stderr + result.stdout
    assert result.returncode != 0, f"{case}: accepted\n{out[-3000:]}"
    assert "Job stats" not in out  # refused while parsing: nothing scheduled
    for word in expected:
        assert word in out, f"{case}: {word!r} not in the error\n{out[-3000:]}"
