# Stage 4: explorations (continuation + branch switching) and the phase diagrams (Figs 7, 8,
# the 3-D diagram). One exploration per parameter point; its files follow the pattern
#   results/<scene>/path/mu_ratio~M/growth_ratio~G/width~W.{nc,json}
# so `snakemake -c2 results/paper/path/mu_ratio~10/growth_ratio~1/width~4.json` reruns one.

PATH_CFG = config["path"]
W4 = num(PATH_CFG["width_over_lcrw"])
UNIFORM_RG = num(PATH_CFG["uniform"]["growth_ratio"])
UNIFORM = [num(m) for m in PATH_CFG["uniform"]["mu_ratios"]]
DIFF = PATH_CFG["differential"]
DIFF_RUNS = [(num(p["mu_ratio"]), num(r)) for p in DIFF for r in p["growth_ratios"]]
DIFF_ANALYTIC = [f"{num(p['mu_ratio'])}:{num(r)}" for p in DIFF
                 for r in p["analytic_growth_ratios"]]
FIG7_PATHS = [num(m) for m in PATH_CFG["fig7_paths"]]
FIG7_MODES = num(PATH_CFG["fig7_modes"])
# runs listed for the verification report (uniform growth, L = 4 L_crw)
PATH_RUNS = [(m, UNIFORM_RG, W4) for m in UNIFORM]


def path_file(mu, rg, w, ext):
    return f"{R}/path/mu_ratio~{mu}/growth_ratio~{rg}/width~{w}.{ext}"


rule path:
    output:
        nc=f"{R}/path/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}.nc",
        json=f"{R}/path/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}.json",
    params:
        nu=config["nu"],
        mesh=PATH_CFG["mesh"],
        steps=PATH_CFG["max_steps"],
        depth=PATH_CFG["max_depth"],
        # provenance: only what this run depends on (adding a parameter point elsewhere in
        # the config must not rerun the others)
        cfg=lambda wc: json.dumps(
            {"scene": config["scene"], "nu": config["nu"],
             "path": {k: PATH_CFG[k] for k in ("mesh", "max_steps", "max_depth")},
             "point": dict(wc)}, sort_keys=True),
    resources:
        mem_mb=2500,
        runtime=30,
    log:
        f"{R}/logs/path/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}.log",
    benchmark:
        f"{R}/benchmarks/path/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}.tsv"
    shell:
        "wrinkle path --mu-ratio {wildcards.mu} --growth-ratio {wildcards.rg} "
        "--width-over-lcrw {wildcards.w} --nu {params.nu} --mesh {params.mesh} "
        "--max-steps {params.steps} --max-depth {params.depth} "
        "--out {output.nc} --config {params.cfg:q} --json > {output.json}.tmp 2> {log} "
        "&& mv {output.json}.tmp {output.json}"


rule phase_uniform:
    input:
        [path_file(m, UNIFORM_RG, W4, "json") for m in UNIFORM],
    output:
        f"{R}/phase/uniform.nc",
    params:
        nu=config["nu"],
        cfg=cfg_json("path"),
    log:
        f"{R}/logs/phase_uniform.log",
    benchmark:
        f"{R}/benchmarks/phase_uniform.tsv"
    shell:
        "wrinkle phase {input} --nu {params.nu} --out {output} --config {params.cfg:q} "
        "--json > {log} 2>&1"


rule phase_differential:
    input:
        [path_file(m, r, W4, "json") for m, r in DIFF_RUNS],
    output:
        f"{R}/phase/differential.nc",
    params:
        nu=config["nu"],
        analytic=" ".join(DIFF_ANALYTIC),
        kinks=" ".join(num(p["mu_ratio"]) for p in DIFF),
        cfg=cfg_json("path"),
    log:
        f"{R}/logs/phase_differential.log",
    benchmark:
        f"{R}/benchmarks/phase_differential.tsv"
    shell:
        "wrinkle phase {input} --analytic {params.analytic} --kink-mu-ratios {params.kinks} "
        "--nu {params.nu} --out {output} --config {params.cfg:q} --json > {log} 2>&1"


rule fig7:
    input:
        phase=rules.phase_uniform.output,
        paths=[path_file(m, UNIFORM_RG, W4, "nc") for m in FIG7_PATHS],
        modes=path_file(FIG7_MODES, UNIFORM_RG, W4, "nc"),
    output:
        multiext(f"{R}/figures/fig7", ".pdf", ".png"),
    params:
        stem=f"{R}/figures/fig7",
    log:
        f"{R}/logs/fig7.log",
    benchmark:
        f"{R}/benchmarks/fig7.tsv"
    shell:
        "wrinkle plot fig7 {input.phase} {input.paths} --modes {input.modes} "
        "--stem {params.stem} > {log} 2>&1"


rule fig8:
    input:
        rules.phase_differential.output,
    output:
        multiext(f"{R}/figures/fig8", ".pdf", ".png"),
    params:
        stem=f"{R}/figures/fig8",
    log:
        f"{R}/logs/fig8.log",
    benchmark:
        f"{R}/benchmarks/fig8.tsv"
    shell:
        "wrinkle plot fig8 {input} --stem {params.stem} > {log} 2>&1"


rule phase3d:
    input:
        rules.phase_uniform.output,
        rules.phase_differential.output,
    output:
        multiext(f"{R}/figures/phase3d", ".pdf", ".png"),
    params:
        stem=f"{R}/figures/phase3d",
    log:
        f"{R}/logs/phase3d.log",
    benchmark:
        f"{R}/benchmarks/phase3d.tsv"
    shell:
        "wrinkle plot phase3d {input} --stem {params.stem} > {log} 2>&1"


rule accuracy_path_data:
    output:
        f"{R}/accuracy/path_error_vs_runtime.nc",
    params:
        a=config["accuracy_path"],
        levels=" ".join(str(x) for x in config["accuracy_path"]["levels"]),
        factors=" ".join(num(x) for x in config["accuracy_path"]["ds_factors"]),
        nu=config["nu"],
        # provenance: the study's own settings (not the level check's points)
        cfg=json.dumps(
            {"scene": config["scene"], "nu": config["nu"],
             "accuracy_path": {k: v for k, v in config["accuracy_path"].items()
                               if k != "level_check"}}, sort_keys=True),
    log:
        f"{R}/logs/accuracy_path.log",
    benchmark:
        f"{R}/benchmarks/accuracy_path.tsv"
    shell:
        "wrinkle accuracy-path --mu-ratio {params.a[mu_ratio]} "
        "--growth-ratio {params.a[growth_ratio]} --width-over-lcrw {params.a[width_over_lcrw]} "
        "--levels {params.levels} --ds-factors {params.factors} "
        "--max-depth {params.a[max_depth]} --nu {params.nu} --out {output} "
        "--config {params.cfg:q} --json > {log} 2>&1"


LEVEL_CHECK = config["accuracy_path"].get("level_check")


def level_check_files():
    """The level check's explorations (one per point and mesh level), empty without one."""
    if not LEVEL_CHECK:
        return []
    w = num(LEVEL_CHECK["width_over_lcrw"])
    return [
        f"{R}/accuracy/level_check/mu_ratio~{num(p['mu_ratio'])}/"
        f"growth_ratio~{num(p['growth_ratio'])}/width~{w}/mesh~{k}.json"
        for p in LEVEL_CHECK["points"]
        for k in p["meshes"]
    ]


# One exploration of a phase-diagram point repeated on other meshes: is the observable phase
# sequence (which the phase intervals rest on) the same as at the scene's mesh?
rule path_level_check:
    output:
        nc=f"{R}/accuracy/level_check/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/mesh~{{mesh}}.nc",
        json=f"{R}/accuracy/level_check/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/mesh~{{mesh}}.json",
    params:
        depth=(LEVEL_CHECK or {}).get("max_depth", 4),
        nu=config["nu"],
        # provenance: this point only (adding a point must not rerun the others)
        cfg=lambda wc: json.dumps(
            {"scene": config["scene"], "nu": config["nu"],
             "level_check": {"max_depth": (LEVEL_CHECK or {}).get("max_depth", 4),
                             "point": dict(wc)}}, sort_keys=True),
    resources:
        mem_mb=3000,
        runtime=30,
    log:
        f"{R}/logs/level_check/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/mesh~{{mesh}}.log",
    benchmark:
        f"{R}/benchmarks/level_check/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/mesh~{{mesh}}.tsv"
    shell:
        "wrinkle path --mu-ratio {wildcards.mu} --growth-ratio {wildcards.rg} "
        "--width-over-lcrw {wildcards.w} --nu {params.nu} --mesh {wildcards.mesh} "
        "--max-depth {params.depth} --no-crease-pathway --out {output.nc} "
        "--config {params.cfg:q} --json > {output.json}.tmp 2> {log} "
        "&& mv {output.json}.tmp {output.json}"


rule accuracy_path:
    input:
        rules.accuracy_path_data.output,
    output:
        multiext(f"{R}/accuracy/path_error_vs_runtime", ".pdf", ".png"),
    params:
        stem=f"{R}/accuracy/path_error_vs_runtime",
    log:
        f"{R}/logs/accuracy_path_plot.log",
    benchmark:
        f"{R}/benchmarks/accuracy_path_plot.tsv"
    shell:
        "wrinkle plot accuracy-path {input} --stem {params.stem} > {log} 2>&1"


# Fig 9: stable states off the natural loading path and modal nudging (Sec. 5.3).
MULTI = config["multistability"]
MULTI_W = [num(w) for w in MULTI["widths"]]
# what a search depends on (the checks on other meshes are separate jobs)
MULTI_RUN = {k: v for k, v in MULTI.items() if k not in ("check_meshes", "check_searches")}


def multistability_search_check_files():
    """Fig 9 searches repeated on another mesh for some dent spacings (rule below), for the
    scene's Fig 9 widths only (a scene without Fig 9 runs none)."""
    return [
        f"{R}/accuracy/multistability_check/width~{num(c['width'])}/mesh~{c['mesh']}/"
        f"blocks~{'-'.join(num(b) for b in c['blocks'])}.json"
        for c in MULTI.get("check_searches", [])
        if num(c["width"]) in MULTI_W
    ]


def multistability_check_files():
    """Fig 9's loading paths explored again on other meshes (rule path_level_check)."""
    mu, rg = num(MULTI["mu_ratio"]), num(MULTI["growth_ratio"])
    return [
        f"{R}/accuracy/level_check/mu_ratio~{mu}/growth_ratio~{rg}/width~{w}/mesh~{k}.json"
        for w in MULTI_W
        for k in MULTI.get("check_meshes", [])
    ]


def search_check_layouts(wc):
    """``--layout`` options of the search check ``wc`` (its config entry's ``layouts``)."""
    return " ".join(
        "--layout " + ",".join(num(x) for x in lay)
        for c in MULTI.get("check_searches", [])
        if num(c["width"]) == wc.w and c["mesh"] == int(wc.mesh)
        and "-".join(num(b) for b in c["blocks"]) == wc.blocks
        for lay in c.get("layouts", [])
    )


rule multistability:
    output:
        nc=f"{R}/multistability/width~{{w}}.nc",
        json=f"{R}/multistability/width~{{w}}.json",
    params:
        m=MULTI_RUN,
        nudge=" ".join(num(d) for d in MULTI["nudge"]),
        blocks=" ".join(num(b) for b in MULTI["blocks"]),
        layouts=lambda wc: " ".join(
            "--layout " + ",".join(num(x) for x in lay["dents"])
            for lay in MULTI.get("layouts", [])
            if num(lay["width"]) == wc.w
        ),
        nu=config["nu"],
        cfg=lambda wc: json.dumps(
            {"scene": config["scene"], "nu": config["nu"], "multistability": MULTI_RUN,
             "point": dict(wc)}, sort_keys=True),
    # the longest jobs of the scene: start them first so that the explorations fill the other
    # core instead of leaving a 20-min tail
    priority: 10
    resources:
        mem_mb=4500,
        runtime=90,
    log:
        f"{R}/logs/multistability/width~{{w}}.log",
    benchmark:
        f"{R}/benchmarks/multistability/width~{{w}}.tsv"
    shell:
        "wrinkle multistability --mu-ratio {params.m[mu_ratio]} "
        "--growth-ratio {params.m[growth_ratio]} --width-over-lcrw {wildcards.w} "
        "--nu {params.nu} --mesh {params.m[mesh]} --blocks {params.blocks} {params.layouts} "
        "--delta {params.m[delta]} --nudge {params.nudge} --out {output.nc} --config {params.cfg:q} "
        "--json > {output.json}.tmp 2> {log} && mv {output.json}.tmp {output.json}"


# A search repeated on a finer mesh for the dent spacings whose states the verdicts rest on
# (no nudging): does a state found unstable stay unstable?
rule multistability_search_check:
    output:
        nc=f"{R}/accuracy/multistability_check/width~{{w}}/mesh~{{mesh}}/blocks~{{blocks}}.nc",
        json=f"{R}/accuracy/multistability_check/width~{{w}}/mesh~{{mesh}}/blocks~{{blocks}}.json",
    params:
        m=MULTI_RUN,
        nu=config["nu"],
        blocks=lambda wc: wc.blocks.replace("-", " "),
        layouts=search_check_layouts,
        cfg=lambda wc: json.dumps(
            {"scene": config["scene"], "nu": config["nu"], "multistability": MULTI_RUN,
             "check": dict(wc), "check_layouts": search_check_layouts(wc)}, sort_keys=True),
    resources:
        mem_mb=4000,
        runtime=60,
    log:
        f"{R}/logs/multistability_check/width~{{w}}/mesh~{{mesh}}/blocks~{{blocks}}.log",
    benchmark:
        f"{R}/benchmarks/multistability_check/width~{{w}}/mesh~{{mesh}}/blocks~{{blocks}}.tsv"
    shell:
        "wrinkle multistability --mu-ratio {params.m[mu_ratio]} "
        "--growth-ratio {params.m[growth_ratio]} --width-over-lcrw {wildcards.w} "
        "--nu {params.nu} --mesh {wildcards.mesh} --blocks {params.blocks} {params.layouts} "
        "--delta {params.m[delta]} --nudge --out {output.nc} --config {params.cfg:q} "
        "--json > {output.json}.tmp 2> {log} && mv {output.json}.tmp {output.json}"


rule fig9:
    input:
        [f"{R}/multistability/width~{w}.nc" for w in MULTI_W],
    output:
        multiext(f"{R}/figures/fig9", ".pdf", ".png"),
    params:
        stem=f"{R}/figures/fig9",
    log:
        f"{R}/logs/fig9.log",
    benchmark:
        f"{R}/benchmarks/fig9.tsv"
    shell:
        "wrinkle plot fig9 {input} --stem {params.stem} > {log} 2>&1"
