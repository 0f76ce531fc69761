# Converged post-critical numbers: one job per decisive point and refinement family of the FE
# discretisation (wrinkle convergence); on demand, `snakemake -c2 convergence`.


rule convergence_point:
    output:
        nc=f"{R}/convergence/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/family~{{family}}.nc",
        json=f"{R}/convergence/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/family~{{family}}.json",
    log:
        f"{R}/logs/convergence/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/family~{{family}}.log",
    benchmark:
        f"{R}/benchmarks/convergence/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/family~{{family}}.tsv"
    wildcard_constraints:
        family=r"[a-z]+",
    threads: 2
    resources:
        mem_mb=6000,
        runtime=60,
    params:
        nu=config["nu"],
        max_depth=CONV.get("max_depth", 3),
        cfg=lambda wc: json.dumps(
            {
                "scene": config["scene"],
                "nu": config["nu"],
                "max_depth": CONV.get("max_depth", 3),
                "point": dict(wc),
            },
            sort_keys=True,
        ),
    shell:
        "wrinkle convergence --mu-ratio {wildcards.mu} --growth-ratio {wildcards.rg} "
        "--width-over-lcrw {wildcards.w} --nu {params.nu} --family {wildcards.family} "
        "--max-depth {params.max_depth} --workers {threads} --out {output.nc} "
        "--config {params.cfg:q} --json > {output.json}.tmp 2> {log} "
        "&& mv {output.json}.tmp {output.json}"


rule convergence:
    input:
        CONV_FILES,
