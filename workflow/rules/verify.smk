# Verification report: paper value beside ours, one row per checked quantity.


rule verify:
    input:
        accuracy_critical=rules.accuracy_critical_data.output[0],
        c1_boundary=rules.c1.output[0],
        accuracy_c1=rules.accuracy_c1_data.output[0],
        table2=rules.table2.output.nc,
        fe_verdicts=rules.fe_verdicts.output[0],
        # every exploration (the level check compares differential points too)
        paths=list(
            dict.fromkeys(
                [path_file(m, r, w, "json") for m, r, w in PATH_RUNS]
                + [path_file(m, r, W4, "json") for m, r in DIFF_RUNS]
            )
        ),
        phase=[rules.phase_uniform.output[0]] if UNIFORM else [],
        phase_differential=[rules.phase_differential.output[0]] if DIFF_RUNS else [],
        multistability=[f"{R}/multistability/width~{w}.json" for w in MULTI_W],
        accuracy_fe=rules.accuracy_fe_data.output[0],
        accuracy_path=rules.accuracy_path_data.output[0],
        level_check=level_check_files(),
        multistability_check=multistability_check_files(),
        multistability_search_check=multistability_search_check_files(),
        fe_width=[
            fe_width_file(m, num(config["fig3"]["growth_ratio"])) for m in FE_FIG3
        ]
        + [fe_width_file(m, r) for m, r in FE_FIG4],
        bloch=BLOCH_FILES,
        bloch_fe=BLOCH_FE_FILES,
        convergence=CONV_REPORT,
        convergence_on_demand=CONV_ON_DEMAND,
        multistability_convergence=MS_CONV_REPORT,
        multistability_states=MS_BAR_FILES_JSON + MS_STATE_REPORT,
        paper_values=config["paper_values"],
    output:
        md=f"{R}/verification.md",
        nc=f"{R}/verification.nc",
    log:
        f"{R}/logs/verify.log",
    benchmark:
        f"{R}/benchmarks/verify.tsv"
    params:
        cfg=cfg_json("path", "accuracy_path", "multistability"),
        fe_width=lambda wc, input: ",".join(input.fe_width),
        paths=lambda wc, input: ",".join(input.paths),
        phase=lambda wc, input: " ".join(
            f"{k}={v[0]}"
            for k, v in (
                ("phase_uniform", input.phase),
                ("phase_differential", input.phase_differential),
            )
            if v
        )
        + (
            " multistability=" + ",".join(input.multistability)
            if input.multistability
            else ""
        )
        + (" level_check=" + ",".join(input.level_check) if input.level_check else "")
        + "".join(
            f" {k}=" + ",".join(v)
            for k, v in (
                ("multistability_check", input.multistability_check),
                ("multistability_search_check", input.multistability_search_check),
                ("bloch", input.bloch),
                ("bloch_fe", input.bloch_fe),
                ("convergence", input.convergence),
                ("convergence_on_demand", input.convergence_on_demand),
                ("multistability_convergence", input.multistability_convergence),
                ("multistability_states", input.multistability_states),
            )
            if v
        ),
    shell:
        "wrinkle verify --paper-values {input.paper_values} "
        "--inputs accuracy_critical={input.accuracy_critical} c1_boundary={input.c1_boundary} "
        "accuracy_c1={input.accuracy_c1} table2={input.table2} accuracy_fe={input.accuracy_fe} "
        "accuracy_path={input.accuracy_path} "
        "fe_width={params.fe_width} fe_verdicts={input.fe_verdicts} paths={params.paths} "
        "{params.phase} "
        "--out-md {output.md} --out-nc {output.nc} --config {params.cfg:q} --json > {log} 2>&1"


# The report as one HTML page: the reviewer's entry in snakemake --report
rule verification_html:
    input:
        f"{R}/verification.nc",
    output:
        report(
            f"{R}/verification.html",
            caption="../report/verification.rst",
            category="Tables and verification",
        ),
    log:
        f"{R}/logs/verification_html.log",
    benchmark:
        f"{R}/benchmarks/verification_html.tsv"
    shell:
        "wrinkle verification-html --report {input} --out {output} 2> {log}"


# Each paper figure's and study's report rows as a page beside its figure in the report
rule figure_rows:
    input:
        f"{R}/verification.nc",
    output:
        [
            report(
                f"{R}/verification/{slug(f.key)}.html",
                caption="../report/figure_rows.rst",
                category="Figures",
                subcategory=f.key,
                labels={"figure": f.key, "shows": "report rows"},
            )
            for f in FIGURES
        ],
    log:
        f"{R}/logs/figure_rows.log",
    benchmark:
        f"{R}/benchmarks/figure_rows.tsv"
    params:
        out=lambda wc, output: os.path.dirname(output[0]),
    shell:
        "wrinkle verification-html --report {input} --figures-dir {params.out} 2> {log}"


# Study summary: error vs run time of every stage at the scene's settings, cost per figure.
rule summary:
    input:
        critical=rules.accuracy_critical_data.output[0],
        c1=rules.accuracy_c1_data.output[0],
        fe=rules.accuracy_fe_data.output[0],
        path=rules.accuracy_path_data.output[0],
        bloch=BLOCH_FILES,
        phases=(rules.phase_uniform.output if UNIFORM else [])
        + (rules.phase_differential.output if DIFF_RUNS else []),
        # after everything else, so that every benchmark file exists
        done=[rules.verify.output.md]
        + (rules.fig7.output if UNIFORM else [])
        + (rules.fig8.output if DIFF_RUNS else [])
        + (rules.fig9.output if MULTI_W else []),
    output:
        md=report(
            f"{R}/summary.md",
            caption="../report/summary.rst",
            category="Accuracy studies",
        ),
        fig=multiext(f"{R}/figures/summary", ".pdf", ".png"),
    log:
        f"{R}/logs/summary.log",
    benchmark:
        f"{R}/benchmarks/summary.tsv"
    params:
        stem=lambda wc, output: stem(wc, output.fig),
        bench=f"{R}/benchmarks",
        level=config["fe"]["level"],
        mesh="" if PATH_LEVEL is None else f"--mesh {PATH_LEVEL}",
        scene=config["scene"],
    shell:
        "wrinkle summary --critical {input.critical} --c1 {input.c1} --fe {input.fe} "
        "--path {input.path} --bloch {input.bloch} --fe-level {params.level} {params.mesh} --phases {input.phases} "
        "--benchmarks {params.bench} --scene {params.scene} --out-md {output.md} "
        "--stem {params.stem} --json > {log} 2>&1"
