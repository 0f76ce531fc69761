# Stage 1: exact and asymptotic critical states (Figs 3, 4, 5) and their accuracy study.


rule critical_uniform:
    output:
        f"{R}/critical/uniform.nc",
    log:
        f"{R}/logs/critical_uniform.log",
    benchmark:
        f"{R}/benchmarks/critical_uniform.tsv"
    params:
        rg=config["fig3"]["growth_ratio"],
        r=config["fig3"]["mu_ratio"],
        nu=config["nu"],
        cfg=cfg_json("fig3"),
    shell:
        "wrinkle sweep-mu --growth-ratio {params.rg} --nu {params.nu} "
        "--mu-min {params.r[min]} --mu-max {params.r[max]} --num {params.r[num]} "
        "--out {output} --config {params.cfg:q} --json > {log} 2>&1"


rule critical_growth:
    output:
        f"{R}/critical/growth/mu_ratio~{{mu}}.nc",
    log:
        f"{R}/logs/critical_growth/mu_ratio~{{mu}}.log",
    benchmark:
        f"{R}/benchmarks/critical_growth/mu_ratio~{{mu}}.tsv"
    params:
        panel=fig4_panel,
        nu=config["nu"],
        cfg=cfg_json("fig4"),
    shell:
        "wrinkle sweep-growth --mu-ratio {wildcards.mu} --nu {params.nu} "
        "--rg-max {params.panel[growth_ratio_max]} --num {params.panel[num]} "
        "--out {output} --config {params.cfg:q} --json > {log} 2>&1"


rule kh_curve:
    output:
        f"{R}/critical/curve/mu_ratio~{{mu}}/growth_ratio~{{rg}}.nc",
    log:
        f"{R}/logs/kh_curve/mu_ratio~{{mu}}/growth_ratio~{{rg}}.log",
    benchmark:
        f"{R}/benchmarks/kh_curve/mu_ratio~{{mu}}/growth_ratio~{{rg}}.tsv"
    params:
        kh=config["fig5"]["kh"],
        nu=config["nu"],
        cfg=cfg_json("fig5"),
    shell:
        "wrinkle curve --mu-ratio {wildcards.mu} --growth-ratio {wildcards.rg} --nu {params.nu} "
        "--kh {params.kh[min]}:{params.kh[max]}:{params.kh[num]} "
        "--out {output} --config {params.cfg:q} --json > {log} 2>&1"


rule accuracy_critical_data:
    output:
        f"{R}/accuracy/critical_error_vs_runtime.nc",
    log:
        f"{R}/logs/accuracy_critical.log",
    benchmark:
        f"{R}/benchmarks/accuracy_critical.tsv"
    params:
        r=config["accuracy"]["mu_ratio"],
        nu=config["nu"],
        cfg=cfg_json("accuracy"),
    shell:
        "wrinkle accuracy-critical --nu {params.nu} --mu-min {params.r[min]} "
        "--mu-max {params.r[max]} --num {params.r[num]} --out {output} "
        "--config {params.cfg:q} --json > {log} 2>&1"


rule accuracy_critical:
    input:
        rules.accuracy_critical_data.output,
    output:
        f"{R}/accuracy/critical_error_vs_runtime.pdf",
        report(
            f"{R}/accuracy/critical_error_vs_runtime.png",
            caption="../report/accuracy_critical.rst",
            category="Accuracy studies",
        ),
    log:
        f"{R}/logs/accuracy_critical_plot.log",
    benchmark:
        f"{R}/benchmarks/accuracy_critical_plot.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot accuracy-critical {input} --stem {params.stem} > {log} 2>&1"


rule fig3:
    input:
        exact=rules.critical_uniform.output,
        fe=[fe_width_file(m, num(config["fig3"]["growth_ratio"])) for m in FE_FIG3],
    output:
        f"{R}/figures/fig3.pdf",
        figure_report("fig3", "../report/fig3.rst"),
    log:
        f"{R}/logs/fig3.log",
    benchmark:
        f"{R}/benchmarks/fig3.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot fig3 {input.exact} --fe {input.fe} --stem {params.stem} > {log} 2>&1"


rule fig4:
    input:
        exact=expand(f"{R}/critical/growth/mu_ratio~{{mu}}.nc", mu=FIG4_MU),
        fe=[fe_width_file(m, r) for m, r in FE_FIG4],
    output:
        f"{R}/figures/fig4.pdf",
        figure_report("fig4", "../report/fig4.rst"),
    log:
        f"{R}/logs/fig4.log",
    benchmark:
        f"{R}/benchmarks/fig4.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot fig4 {input.exact} --fe {input.fe} --stem {params.stem} > {log} 2>&1"


rule fig5:
    input:
        expand(
            f"{R}/critical/curve/mu_ratio~{FIG5_MU}/growth_ratio~{{rg}}.nc", rg=FIG5_RG
        ),
    output:
        f"{R}/figures/fig5.pdf",
        figure_report("fig5", "../report/fig5.rst"),
    log:
        f"{R}/logs/fig5.log",
    benchmark:
        f"{R}/benchmarks/fig5.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot fig5 {input} --stem {params.stem} > {log} 2>&1"


# Stage 2: weakly nonlinear coefficient c1 and the super/subcritical boundary (Fig 6).
rule c1:
    output:
        f"{R}/c1/boundary.nc",
    log:
        f"{R}/logs/c1.log",
    benchmark:
        f"{R}/benchmarks/c1.tsv"
    threads: 2
    params:
        r=config["fig6"]["mu_ratio"],
        nu=config["nu"],
        cfg=cfg_json("fig6"),
    shell:
        "wrinkle c1-curve --nu {params.nu} --mu-min {params.r[min]} --mu-max {params.r[max]} "
        "--num {params.r[num]} --workers {threads} --out {output} --config {params.cfg:q} "
        "--json > {log} 2>&1"


rule accuracy_c1_data:
    output:
        nc=f"{R}/accuracy/c1_error_vs_runtime.nc",
        md=report(
            f"{R}/accuracy/c1_error_vs_runtime.md",
            caption="../report/accuracy_c1_table.rst",
            category="Accuracy studies",
        ),
    log:
        f"{R}/logs/accuracy_c1.log",
    benchmark:
        f"{R}/benchmarks/accuracy_c1.tsv"
    params:
        nu=config["nu"],
        cfg=cfg_json(),
    shell:
        "wrinkle accuracy-c1 --nu {params.nu} --out {output.nc} --config {params.cfg:q} "
        "--json > {log} 2>&1"


rule accuracy_c1:
    input:
        rules.accuracy_c1_data.output[0],
    output:
        f"{R}/accuracy/c1_error_vs_runtime.pdf",
        report(
            f"{R}/accuracy/c1_error_vs_runtime.png",
            caption="../report/accuracy_c1.rst",
            category="Accuracy studies",
        ),
    log:
        f"{R}/logs/accuracy_c1_plot.log",
    benchmark:
        f"{R}/benchmarks/accuracy_c1_plot.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot accuracy-c1 {input} --stem {params.stem} > {log} 2>&1"


rule fig6:
    input:
        exact=rules.c1.output,
        fe=f"{R}/c1/fe_verdicts.nc",
    output:
        f"{R}/figures/fig6.pdf",
        figure_report("fig6", "../report/fig6.rst"),
    log:
        f"{R}/logs/fig6.log",
    benchmark:
        f"{R}/benchmarks/fig6.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot fig6 {input.exact} --fe {input.fe} --stem {params.stem} > {log} 2>&1"


rule fe_verdicts:
    output:
        f"{R}/c1/fe_verdicts.nc",
    log:
        f"{R}/logs/fe_verdicts.log",
    benchmark:
        f"{R}/benchmarks/fe_verdicts.tsv"
    threads: 2
    params:
        mus=",".join(num(m) for m in config["fe"]["fig6_mu_ratios"]),
        nu=config["nu"],
        cfg=cfg_json("fe"),
    shell:
        "wrinkle fe-verdicts --mu-ratios {params.mus} --nu {params.nu} --workers {threads} "
        "--out {output} --config {params.cfg:q} --json > {log} 2>&1"
