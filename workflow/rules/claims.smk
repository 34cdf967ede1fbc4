# The claims table (docs/pipeline.md §6): every checkable statement of the paper, measured on the result
# files, PASS or FAIL, per convention and per GITT switch setting. The inputs (claims: in config.yaml,
# granflow.pipeline.plan.Plan.claims_inputs) are named inputs: a missing one stops the rule (Snakemake's
# MissingInputException, and granflow.claims.MissingInput in the script): never a partial table.


rule claims:
    input:
        **CLAIMS_INPUTS,
        **({"reconstructions": "results/gitt/reconstructions.nc"} if LIQUID_GAS_NAMES else {}),
    output:
        csv=report(
            "results/claims.csv",
            caption="../report/claims.rst",
            category="Claims",
            labels={"table": "claims"},
        ),
        nc="results/claims.nc",
    params:
        conventions=list((config.get("claims") or {}).get("conventions", ["paper", "consistent"])),
        settings=[k for k in CLAIMS_INPUTS if k.startswith("setting_")],
        reconstructions=LIQUID_GAS_NAMES,
        # the calibration map's rows, from the versioned file (workflow/rules/calibration.smk; included later: lambdas)
        calibrations=lambda wc: CALIBRATION_NAMES if CALIBRATION_DATA != "absent" else [],
        calibration=lambda wc: CALIBRATION_DATA,
        code=CODE("claims.py"),
        grains=GRAINS_DATA,
    log:
        "results/logs/claims.log",
    benchmark:
        "results/benchmarks/claims.tsv"
    threads: 1
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/claims.py"
