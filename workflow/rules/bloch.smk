# Beyond the paper: the infinite bilayer's periodic wrinkle, Bloch-Floquet stability (B2 with
# its refinement study, the stability boundary g_f(q)); one job per (mu_f/mu_s, r_g), and the
# FE model's first loss of stability at the widths and meshes it is compared at.


rule bloch_point:
    output:
        f"{R}/bloch/mu_ratio~{{mu}}/growth_ratio~{{rg}}.nc",
    log:
        f"{R}/logs/bloch/mu_ratio~{{mu}}/growth_ratio~{{rg}}.log",
    benchmark:
        f"{R}/benchmarks/bloch/mu_ratio~{{mu}}/growth_ratio~{{rg}}.tsv"
    resources:
        mem_mb=2000,
        runtime=20,
    params:
        nu=config["nu"],
        q=config["bloch"]["q_points"],
        # provenance: what this point depends on (another point must not rerun it)
        cfg=lambda wc: json.dumps(
            {
                "scene": config["scene"],
                "nu": config["nu"],
                "bloch": {"q_points": config["bloch"]["q_points"]},
                "point": dict(wc),
            },
            sort_keys=True,
        ),
    shell:
        "wrinkle bloch --mu-ratio {wildcards.mu} --growth-ratio {wildcards.rg} --nu {params.nu} "
        "--q-points {params.q} --out {output} --config {params.cfg:q} --json > {log} 2>&1"


rule bloch_fe:
    output:
        nc=f"{R}/bloch/fe/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/mesh~{{mesh}}.nc",
        json=f"{R}/bloch/fe/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/mesh~{{mesh}}.json",
    log:
        f"{R}/logs/bloch_fe/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/mesh~{{mesh}}.log",
    benchmark:
        f"{R}/benchmarks/bloch_fe/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/mesh~{{mesh}}.tsv"
    wildcard_constraints:
        mesh=r"[A-Za-z0-9]+",
    resources:
        # peak 2.4 GB at p = 6 and L = 2 L_crw, 3.2 GB at p = 5 and 4.5 GB at p = 6 for 4 L_crw
        mem_mb=lambda wc: 6000 if bloch_fe_degree(wc.mesh) >= 5 else 2500,
        runtime=20,
    params:
        nu=config["nu"],
        # mesh "L" (level L, the 16-node element), "LpN" (level L, degree N) or a label
        disc=lambda wc: bloch_fe_option(wc.mesh),
        cfg=lambda wc: json.dumps(
            {"scene": config["scene"], "nu": config["nu"], "point": dict(wc)},
            sort_keys=True,
        ),
    shell:
        "wrinkle path --mu-ratio {wildcards.mu} --growth-ratio {wildcards.rg} "
        "--width-over-lcrw {wildcards.w} --nu {params.nu} {params.disc} "
        "--max-depth 2 --no-crease-pathway --out {output.nc} --config {params.cfg:q} "
        "--json > {output.json}.tmp 2> {log} && mv {output.json}.tmp {output.json}"


rule bloch:
    input:
        BLOCH_FILES,
    output:
        f"{R}/figures/bloch.pdf",
        figure_report("bloch", "../report/bloch.rst"),
    log:
        f"{R}/logs/bloch_plot.log",
    benchmark:
        f"{R}/benchmarks/bloch_plot.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot bloch {input} --stem {params.stem} > {log} 2>&1"
