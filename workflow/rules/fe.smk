# Stage 3: the FE model: flat-path bifurcations (Table 2), width minimisation (FE points of
# Figs 3 and 4) on fe.discretisation, and the FE accuracy study (the 16-node ladder).


rule fe_width:
    output:
        f"{R}/fe/width/mu_ratio~{{mu}}/growth_ratio~{{rg}}.nc",
    log:
        f"{R}/logs/fe_width/mu_ratio~{{mu}}/growth_ratio~{{rg}}.log",
    benchmark:
        f"{R}/benchmarks/fe_width/mu_ratio~{{mu}}/growth_ratio~{{rg}}.tsv"
    params:
        nu=config["nu"],
        disc=config["fe"]["discretisation"],
        cfg=cfg_json("fe"),
    shell:
        "wrinkle fe-width --mu-ratio {wildcards.mu} --growth-ratio {wildcards.rg} "
        "--nu {params.nu} --discretisation {params.disc} --out {output} --config {params.cfg:q} "
        "--json > {log} 2>&1"


rule table2:
    input:
        paper_values=config["paper_values"],
    output:
        md=report(
            f"{R}/table2.md",
            caption="../report/table2.rst",
            category="Tables and verification",
        ),
        nc=f"{R}/fe/table2.nc",
    log:
        f"{R}/logs/table2.log",
    benchmark:
        f"{R}/benchmarks/table2.tsv"
    params:
        nu=config["nu"],
        disc=config["fe"]["discretisation"],
        cfg=cfg_json("fe"),
    shell:
        "wrinkle table2 --paper-values {input.paper_values} --nu {params.nu} "
        "--discretisation {params.disc} --out-md {output.md} --out-nc {output.nc} "
        "--config {params.cfg:q} --json > {log} 2>&1"


rule accuracy_fe_data:
    output:
        f"{R}/accuracy/fe_error_vs_runtime.nc",
    log:
        f"{R}/logs/accuracy_fe.log",
    benchmark:
        f"{R}/benchmarks/accuracy_fe.tsv"
    params:
        nu=config["nu"],
        levels=" ".join(str(x) for x in config["fe"]["accuracy_levels"]),
        cfg=cfg_json("fe"),
    shell:
        "wrinkle accuracy-fe --nu {params.nu} --levels {params.levels} --out {output} "
        "--config {params.cfg:q} --json > {log} 2>&1"


rule accuracy_fe:
    input:
        rules.accuracy_fe_data.output,
    output:
        f"{R}/accuracy/fe_error_vs_runtime.pdf",
        report(
            f"{R}/accuracy/fe_error_vs_runtime.png",
            caption="../report/accuracy_fe.rst",
            category="Accuracy studies",
        ),
    log:
        f"{R}/logs/accuracy_fe_plot.log",
    benchmark:
        f"{R}/benchmarks/accuracy_fe_plot.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot accuracy-fe {input} --stem {params.stem} > {log} 2>&1"
