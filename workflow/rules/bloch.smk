# Beyond the paper: the infinite bilayer's periodic wrinkle, Bloch-Floquet stability (B2 with
# its refinement study, the stability boundary g_f(q)); one job per (mu_f/mu_s, r_g).


rule bloch_point:
    output:
        f"{R}/bloch/mu_ratio~{{mu}}/growth_ratio~{{rg}}.nc",
    log:
        f"{R}/logs/bloch/mu_ratio~{{mu}}/growth_ratio~{{rg}}.log",
    benchmark:
        f"{R}/benchmarks/bloch/mu_ratio~{{mu}}/growth_ratio~{{rg}}.tsv"
    params:
        nu=config["nu"],
        q=config["bloch"]["q_points"],
        cfg=cfg_json("bloch"),
    shell:
        "wrinkle bloch --mu-ratio {wildcards.mu} --growth-ratio {wildcards.rg} --nu {params.nu} "
        "--q-points {params.q} --out {output} --config {params.cfg:q} --json > {log} 2>&1"


rule bloch:
    input:
        BLOCH_FILES,
    output:
        f"{R}/figures/bloch.pdf",
        report(
            f"{R}/figures/bloch.png", caption="../report/bloch.rst", category="Figures"
        ),
    log:
        f"{R}/logs/bloch_plot.log",
    benchmark:
        f"{R}/benchmarks/bloch_plot.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot bloch {input} --stem {params.stem} > {log} 2>&1"
