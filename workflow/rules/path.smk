# Stage 4: explorations (continuation + branch switching) and the phase diagrams (Figs 7, 8,
# the 3-D diagram). One exploration per parameter point; its files follow the pattern
#   results/<scene>/path/mu_ratio~M/growth_ratio~G/width~W.{nc,json}
# so `snakemake -c2 results/paper/path/mu_ratio~10/growth_ratio~1/width~4.json` reruns one.


rule path:
    output:
        nc=f"{R}/path/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}.nc",
        json=f"{R}/path/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}.json",
    log:
        f"{R}/logs/path/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}.log",
    benchmark:
        f"{R}/benchmarks/path/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}.tsv"
    resources:
        mem_mb=4000,
        runtime=30,
    params:
        nu=config["nu"],
        disc=PATH_CFG["discretisation"],
        bar=PATH_CFG["bar"],
        steps=PATH_CFG["max_steps"],
        depth=PATH_CFG["max_depth"],
        # provenance: only what this run depends on (adding a parameter point elsewhere in
        # the config must not rerun the others)
        cfg=lambda wc: json.dumps(
            {
                "scene": config["scene"],
                "nu": config["nu"],
                "path": {
                    k: PATH_CFG[k]
                    for k in ("discretisation", "bar", "max_steps", "max_depth")
                },
                "point": dict(wc),
            },
            sort_keys=True,
        ),
    shell:
        "wrinkle path --mu-ratio {wildcards.mu} --growth-ratio {wildcards.rg} "
        "--width-over-lcrw {wildcards.w} --nu {params.nu} --discretisation {params.disc} "
        "--bar {params.bar} --max-steps {params.steps} --max-depth {params.depth} "
        "--out {output.nc} --config {params.cfg:q} --json > {output.json}.tmp 2> {log} "
        "&& mv {output.json}.tmp {output.json}"


rule phase_uniform:
    input:
        [path_file(m, UNIFORM_RG, W4, "json") for m in UNIFORM],
    output:
        f"{R}/phase/uniform.nc",
    log:
        f"{R}/logs/phase_uniform.log",
    benchmark:
        f"{R}/benchmarks/phase_uniform.tsv"
    params:
        nu=config["nu"],
        cfg=cfg_json("path"),
    shell:
        "wrinkle phase {input} --nu {params.nu} --out {output} --config {params.cfg:q} "
        "--json > {log} 2>&1"


rule phase_differential:
    input:
        [path_file(m, r, W4, "json") for m, r in DIFF_RUNS],
    output:
        f"{R}/phase/differential.nc",
    log:
        f"{R}/logs/phase_differential.log",
    benchmark:
        f"{R}/benchmarks/phase_differential.tsv"
    params:
        nu=config["nu"],
        analytic=" ".join(DIFF_ANALYTIC),
        kinks=" ".join(num(p["mu_ratio"]) for p in DIFF),
        cfg=cfg_json("path"),
    shell:
        "wrinkle phase {input} --analytic {params.analytic} --kink-mu-ratios {params.kinks} "
        "--nu {params.nu} --out {output} --config {params.cfg:q} --json > {log} 2>&1"


rule phase_grid:
    input:
        [path_file(m, r, W4, "json") for m, r in GRID_RUNS],
    output:
        f"{R}/phase/grid.nc",
    log:
        f"{R}/logs/phase_grid.log",
    benchmark:
        f"{R}/benchmarks/phase_grid.tsv"
    params:
        nu=config["nu"],
        cfg=cfg_json("path"),
    shell:
        "wrinkle phase {input} --nu {params.nu} --out {output} --config {params.cfg:q} "
        "--json > {log} 2>&1"


rule fig7:
    input:
        phase=rules.phase_uniform.output,
        paths=[path_file(m, UNIFORM_RG, W4, "nc") for m in FIG7_PATHS],
        modes=path_file(FIG7_MODES, UNIFORM_RG, W4, "nc"),
    output:
        f"{R}/figures/fig7.pdf",
        figure_report("fig7", "../report/fig7.rst"),
    log:
        f"{R}/logs/fig7.log",
    benchmark:
        f"{R}/benchmarks/fig7.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot fig7 {input.phase} {input.paths} --modes {input.modes} "
        "--stem {params.stem} > {log} 2>&1"


rule fig8:
    input:
        rules.phase_differential.output,
    output:
        f"{R}/figures/fig8.pdf",
        figure_report("fig8", "../report/fig8.rst"),
    log:
        f"{R}/logs/fig8.log",
    benchmark:
        f"{R}/benchmarks/fig8.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot fig8 {input} --stem {params.stem} > {log} 2>&1"


rule phase3d:
    input:
        rules.phase_uniform.output,
        rules.phase_differential.output,
        rules.phase_grid.output if GRID_RUNS else [],
    output:
        f"{R}/figures/phase3d.pdf",
        figure_report("phase3d", "../report/phase3d.rst", "3-D phase diagram"),
    log:
        f"{R}/logs/phase3d.log",
    benchmark:
        f"{R}/benchmarks/phase3d.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot phase3d {input} --stem {params.stem} > {log} 2>&1"


rule accuracy_path_data:
    output:
        f"{R}/accuracy/path_error_vs_runtime.nc",
    log:
        f"{R}/logs/accuracy_path.log",
    benchmark:
        f"{R}/benchmarks/accuracy_path.tsv"
    params:
        a=config["accuracy_path"],
        levels=" ".join(str(x) for x in config["accuracy_path"]["levels"]),
        factors=" ".join(num(x) for x in config["accuracy_path"]["ds_factors"]),
        nu=config["nu"],
        # provenance: the study's own settings (not the level check's points)
        cfg=json.dumps(
            {
                "scene": config["scene"],
                "nu": config["nu"],
                "accuracy_path": {
                    k: v
                    for k, v in config["accuracy_path"].items()
                    if k != "level_check"
                },
            },
            sort_keys=True,
        ),
    shell:
        "wrinkle accuracy-path --mu-ratio {params.a[mu_ratio]} "
        "--growth-ratio {params.a[growth_ratio]} --width-over-lcrw {params.a[width_over_lcrw]} "
        "--levels {params.levels} --ds-factors {params.factors} "
        "--max-depth {params.a[max_depth]} --nu {params.nu} --out {output} "
        "--config {params.cfg:q} --json > {log} 2>&1"


# One exploration of a phase-diagram point (or a Fig 9 width) repeated on another
# discretisation (a 16-node level K or a catalogue label): is the observable phase sequence
# (which the phase intervals rest on) the same as on the scene's?
rule path_level_check:
    output:
        nc=f"{R}/accuracy/level_check/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/mesh~{{mesh}}.nc",
        json=f"{R}/accuracy/level_check/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/mesh~{{mesh}}.json",
    log:
        f"{R}/logs/level_check/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/mesh~{{mesh}}.log",
    benchmark:
        f"{R}/benchmarks/level_check/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/mesh~{{mesh}}.tsv"
    resources:
        mem_mb=3000,
        runtime=30,
    params:
        depth=(LEVEL_CHECK or {}).get("max_depth", 4),
        nu=config["nu"],
        disc=lambda wc: discretisation_option(wc.mesh),
        # provenance: this point only (adding a point must not rerun the others)
        cfg=lambda wc: json.dumps(
            {
                "scene": config["scene"],
                "nu": config["nu"],
                "level_check": {
                    "max_depth": (LEVEL_CHECK or {}).get("max_depth", 4),
                    "point": dict(wc),
                },
            },
            sort_keys=True,
        ),
    shell:
        "wrinkle path --mu-ratio {wildcards.mu} --growth-ratio {wildcards.rg} "
        "--width-over-lcrw {wildcards.w} --nu {params.nu} {params.disc} "
        "--max-depth {params.depth} --no-crease-pathway --out {output.nc} "
        "--config {params.cfg:q} --json > {output.json}.tmp 2> {log} "
        "&& mv {output.json}.tmp {output.json}"


rule accuracy_path:
    input:
        rules.accuracy_path_data.output,
    output:
        f"{R}/accuracy/path_error_vs_runtime.pdf",
        report(
            f"{R}/accuracy/path_error_vs_runtime.png",
            caption="../report/accuracy_path.rst",
            category="Accuracy studies",
        ),
    log:
        f"{R}/logs/accuracy_path_plot.log",
    benchmark:
        f"{R}/benchmarks/accuracy_path_plot.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot accuracy-path {input} --stem {params.stem} > {log} 2>&1"


# Fig 9's search at one width, in parts spread over jobs: the exploration (the observable
# path and g*), one job per dent layout of the homotopy and one per group of the deflated
# searches' seeds (multistability.deflation_parts),
# merged into what one `wrinkle multistability` job writes (wrinkle.path.multistability).
# Every part's file is an intermediate of this run (temp).
rule multistability_explore:
    output:
        temp(f"{R}/multistability/width~{{w}}/explore.pkl"),
    log:
        f"{R}/logs/multistability/width~{{w}}/explore.log",
    benchmark:
        f"{R}/benchmarks/multistability/width~{{w}}/explore.tsv"
    priority: 10
    resources:
        mem_mb=3000,
        runtime=30,
    params:
        search=search_options,
    shell:
        "wrinkle multistability-part {params.search} --width-over-lcrw {wildcards.w} "
        "--part explore --out {output} --json > {log} 2>&1"


rule multistability_part:
    input:
        f"{R}/multistability/width~{{w}}/explore.pkl",
    output:
        temp(f"{R}/multistability/width~{{w}}/part~{{part}}.pkl"),
    log:
        f"{R}/logs/multistability/width~{{w}}/part~{{part}}.log",
    benchmark:
        f"{R}/benchmarks/multistability/width~{{w}}/part~{{part}}.tsv"
    wildcard_constraints:
        part=r"(homotopy|deflation)-\d+",
    # the longest jobs of the scene: start them first so that the explorations fill the other
    # core instead of leaving a tail
    priority: 10
    resources:
        mem_mb=4500,
        runtime=30,
    params:
        search=search_options,
    shell:
        "wrinkle multistability-part {params.search} --width-over-lcrw {wildcards.w} "
        "--part {wildcards.part} --exploration {input} --out {output} --json > {log} 2>&1"


rule multistability:
    input:
        exploration=f"{R}/multistability/width~{{w}}/explore.pkl",
        parts=lambda wc: [
            f"{R}/multistability/width~{wc.w}/part~{p}.pkl"
            for p in search_part_names(wc.w)
        ],
    output:
        nc=f"{R}/multistability/width~{{w}}.nc",
        json=f"{R}/multistability/width~{{w}}.json",
    log:
        f"{R}/logs/multistability/width~{{w}}.log",
    benchmark:
        f"{R}/benchmarks/multistability/width~{{w}}.tsv"
    priority: 10
    resources:
        mem_mb=4500,
        runtime=30,
    params:
        search=search_options,
        cfg=lambda wc: json.dumps(
            {
                "scene": config["scene"],
                "nu": config["nu"],
                "multistability": MULTI_RUN,
                "point": dict(wc),
            },
            sort_keys=True,
        ),
    shell:
        "wrinkle multistability-merge {params.search} --width-over-lcrw {wildcards.w} "
        "--exploration {input.exploration} --parts {input.parts} --out {output.nc} "
        "--config {params.cfg:q} --json > {output.json}.tmp 2> {log} && "
        "mv {output.json}.tmp {output.json}"


# A search repeated on a finer mesh for the dent spacings whose states the verdicts rest on
# (no nudging): does a state found unstable stay unstable?
rule multistability_search_check:
    output:
        nc=f"{R}/accuracy/multistability_check/width~{{w}}/mesh~{{mesh}}/blocks~{{blocks}}.nc",
        json=f"{R}/accuracy/multistability_check/width~{{w}}/mesh~{{mesh}}/blocks~{{blocks}}.json",
    log:
        f"{R}/logs/multistability_check/width~{{w}}/mesh~{{mesh}}/blocks~{{blocks}}.log",
    benchmark:
        f"{R}/benchmarks/multistability_check/width~{{w}}/mesh~{{mesh}}/blocks~{{blocks}}.tsv"
    resources:
        mem_mb=4000,
        runtime=60,
    params:
        m=MULTI_RUN,
        nu=config["nu"],
        blocks=lambda wc: wc.blocks.replace("-", " "),
        layouts=search_check_layouts,
        cfg=lambda wc: json.dumps(
            {
                "scene": config["scene"],
                "nu": config["nu"],
                "multistability": MULTI_RUN,
                "check": dict(wc),
                "check_layouts": search_check_layouts(wc),
            },
            sort_keys=True,
        ),
    shell:
        "wrinkle multistability --mu-ratio {params.m[mu_ratio]} "
        "--growth-ratio {params.m[growth_ratio]} --width-over-lcrw {wildcards.w} "
        "--nu {params.nu} --mesh {wildcards.mesh} --blocks {params.blocks} {params.layouts} "
        "--delta {params.m[delta]} --nudge --out {output.nc} --config {params.cfg:q} "
        "--json > {output.json}.tmp 2> {log} && mv {output.json}.tmp {output.json}"


# The deflated search repeated on another mesh (no homotopy, no nudging): are the states it
# finds at the scene's level found, and stable, on the next coarser one too?
rule multistability_deflation_check:
    output:
        nc=f"{R}/accuracy/multistability_check/width~{{w}}/mesh~{{mesh}}/deflation.nc",
        json=f"{R}/accuracy/multistability_check/width~{{w}}/mesh~{{mesh}}/deflation.json",
    log:
        f"{R}/logs/multistability_check/width~{{w}}/mesh~{{mesh}}/deflation.log",
    benchmark:
        f"{R}/benchmarks/multistability_check/width~{{w}}/mesh~{{mesh}}/deflation.tsv"
    resources:
        mem_mb=4000,
        runtime=60,
    params:
        m=MULTI_RUN,
        nu=config["nu"],
        deflation_at=" ".join(num(t) for t in MULTI["deflation_at"]),
        cfg=lambda wc: json.dumps(
            {
                "scene": config["scene"],
                "nu": config["nu"],
                "multistability": MULTI_RUN,
                "check": dict(wc),
            },
            sort_keys=True,
        ),
    shell:
        "wrinkle multistability --mu-ratio {params.m[mu_ratio]} "
        "--growth-ratio {params.m[growth_ratio]} --width-over-lcrw {wildcards.w} "
        "--nu {params.nu} --mesh {wildcards.mesh} --method deflation "
        "--deflation-at {params.deflation_at} --deflation-modes {params.m[deflation_modes]} "
        "--deflation-parts {params.m[deflation_parts]} --nudge --out {output.nc} --config {params.cfg:q} "
        "--json > {output.json}.tmp 2> {log} && mv {output.json}.tmp {output.json}"


# with `on_demand_in_report` the figure adds the states' ranges on the p family (third row)
rule fig9:
    input:
        ncs=[f"{R}/multistability/width~{w}.nc" for w in MULTI_W],
        states=MS_BAR_FILES
        + (MS_STATE_FILES if CONV.get("on_demand_in_report") else []),
        ties=MS_CONV_FILES if CONV.get("on_demand_in_report") else [],
    output:
        f"{R}/figures/fig9.pdf",
        figure_report("fig9", "../report/fig9.rst"),
    log:
        f"{R}/logs/fig9.log",
    benchmark:
        f"{R}/benchmarks/fig9.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot fig9 {input.ncs} --states {input.states} --ties {input.ties} "
        "--stem {params.stem} > {log} 2>&1"
