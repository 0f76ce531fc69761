# wrinkle: rebuild the paper's figures and tables. Default target = everything built so far.
#   snakemake -c2                                        # paper scene (config/config.yaml)
#   snakemake -c2 --configfile config/scenes/quick.yaml  # quick scene
#   snakemake -c2 fig5                                   # one figure
import json
import os
import sys

from wrinkle.config import ConfigError, validate_config


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


try:
    validate_config(config, workflow.source_path("workflow/schemas/config.schema.yaml"))
except ConfigError as exc:
    sys.stderr.write(f"config error: {exc}\n")
    sys.exit(1)

R = f"results/{config['scene']}"

# One thread per job unless the caller says otherwise: `-c2` runs two jobs side by side, and
# two jobs with two numba/BLAS threads each oversubscribe the two cores (measured: searches ran
# at 58 % of a core). Rules that parallelise do it with worker processes (--workers {threads}).
for _var in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")


def num(x):
    """Wildcard spelling of a parameter value (2.5 -> '2.5', 10.0 -> '10')."""
    return f"{float(x):g}"


def cfg_json(*keys):
    """The resolved config sections a rule depends on, as JSON for provenance."""
    sub = {"scene": config["scene"], "nu": config["nu"]}
    for k in keys:
        sub[k] = config[k]
    return json.dumps(sub, sort_keys=True)


include: "workflow/rules/fe.smk"
include: "workflow/rules/path.smk"
include: "workflow/rules/analytic.smk"
include: "workflow/rules/verify.smk"


rule all:
    default_target: True
    input:
        rules.fig3.output,
        rules.fig4.output,
        rules.fig5.output,
        rules.fig6.output,
        rules.accuracy_critical.output,
        rules.accuracy_c1.output,
        rules.accuracy_fe.output,
        rules.accuracy_path.output,
        rules.table2.output,
        rules.verify.output,
        # scenes without explorations (quick) leave the phase diagrams out
        rules.fig7.output if UNIFORM else [],
        rules.fig8.output if DIFF_RUNS else [],
        rules.phase3d.output if (UNIFORM and DIFF_RUNS) else [],
        rules.fig9.output if MULTI_W else [],
        rules.summary.output,
