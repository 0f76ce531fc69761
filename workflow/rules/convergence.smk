# Converged post-critical numbers: one job per member of a refinement family of the FE
# discretisation at a decisive point (wrinkle convergence --member; a member shared by two
# families runs once), one per family combining them (--members).


rule convergence_member:
    output:
        f"{R}/convergence/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/member~{{member}}.json",
    log:
        f"{R}/logs/convergence/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/member~{{member}}.log",
    benchmark:
        f"{R}/benchmarks/convergence/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/member~{{member}}.tsv"
    wildcard_constraints:
        member="|".join(sorted(set(CANONICAL.values()))),
    resources:
        # measured peaks (L = 4 L_crw): p <= 5 at most 5.3 GB before the pinpointing freed
        # its iterates' factorisations (1d853ce), p = 6 2.7-3.0 GB after it at all six points
        mem_mb=6000,
        runtime=30,
    params:
        nu=config["nu"],
        max_depth=CONV.get("max_depth", 3),
        tie_states=lambda wc: (
            "--tie-states" if (wc.mu, wc.rg, wc.w) in MS_CONV_POINTS else ""
        ),
    shell:
        "wrinkle convergence --mu-ratio {wildcards.mu} --growth-ratio {wildcards.rg} "
        "--width-over-lcrw {wildcards.w} --nu {params.nu} --member {wildcards.member} "
        "--max-depth {params.max_depth} {params.tie_states} --json > {output}.tmp 2> {log} "
        "&& mv {output}.tmp {output}"


rule convergence_point:
    input:
        lambda wc: [
            f"{R}/convergence/mu_ratio~{wc.mu}/growth_ratio~{wc.rg}/width~{wc.w}/member~{m}.json"
            for m in CONV_MEMBERS[wc.family]
        ],
    output:
        nc=f"{R}/convergence/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/family~{{family}}.nc",
        json=f"{R}/convergence/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/family~{{family}}.json",
    log:
        f"{R}/logs/convergence/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/family~{{family}}.log",
    benchmark:
        f"{R}/benchmarks/convergence/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}/family~{{family}}.tsv"
    wildcard_constraints:
        family="|".join(FAMILIES),
    params:
        nu=config["nu"],
        max_depth=CONV.get("max_depth", 3),
        tie_states=lambda wc: (
            "--tie-states" if (wc.mu, wc.rg, wc.w) in MS_CONV_POINTS else ""
        ),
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
        "--max-depth {params.max_depth} {params.tie_states} --members {input} "
        "--out {output.nc} "
        "--config {params.cfg:q} --json > {output.json}.tmp 2> {log} "
        "&& mv {output.json}.tmp {output.json}"


rule convergence:
    input:
        CONV_FILES + MS_CONV_FILES + MS_STATE_FILES,


# Fig 9's search states on a family: every state the scene's search kept (its netCDF) carried
# to each member, corrected and followed to the ends of its stable stretch (one job per
# member, each started from the previous member's states where it found them: --seed), then
# both ends extrapolated per state (wrinkle search-states --members)
rule search_states_member:
    input:
        unpack(previous_member_states),
        states=f"{R}/multistability/width~{{w}}.nc",
    output:
        json=f"{R}/convergence/multistability/width~{{w}}/states~{{family}}/member~{{member}}.json",
        nc=f"{R}/convergence/multistability/width~{{w}}/states~{{family}}/member~{{member}}.nc",
    log:
        f"{R}/logs/convergence/multistability/width~{{w}}/states~{{family}}/member~{{member}}.log",
    benchmark:
        f"{R}/benchmarks/convergence/multistability/width~{{w}}/states~{{family}}/member~{{member}}.tsv"
    wildcard_constraints:
        member="|".join(sorted(set(CANONICAL.values()))),
        family="|".join(FAMILIES),
    resources:
        mem_mb=6000,
        runtime=60,
    params:
        m=MULTI,
        nu=config["nu"],
        seed=lambda wc, input: f"--seed {input.seed}" if "seed" in input.keys() else "",
    shell:
        "wrinkle search-states --mu-ratio {params.m[mu_ratio]} "
        "--growth-ratio {params.m[growth_ratio]} --width-over-lcrw {wildcards.w} "
        "--nu {params.nu} --states {input.states} --member {wildcards.member} {params.seed} "
        "--out {output.nc} --json > {output.json}.tmp 2> {log} "
        "&& mv {output.json}.tmp {output.json}"


rule search_states:
    input:
        states=f"{R}/multistability/width~{{w}}.nc",
        members=lambda wc: [
            f"{R}/convergence/multistability/width~{wc.w}/states~{wc.family}/member~{m}.json"
            for m in CONV_MEMBERS[wc.family]
        ],
    output:
        nc=f"{R}/convergence/multistability/width~{{w}}/states~{{family}}.nc",
        json=f"{R}/convergence/multistability/width~{{w}}/states~{{family}}.json",
    log:
        f"{R}/logs/convergence/multistability/width~{{w}}/states~{{family}}.log",
    benchmark:
        f"{R}/benchmarks/convergence/multistability/width~{{w}}/states~{{family}}.tsv"
    wildcard_constraints:
        family="|".join(FAMILIES),
    params:
        m=MULTI,
        nu=config["nu"],
        cfg=lambda wc: json.dumps(
            {"scene": config["scene"], "nu": config["nu"], "point": dict(wc)},
            sort_keys=True,
        ),
    shell:
        "wrinkle search-states --mu-ratio {params.m[mu_ratio]} "
        "--growth-ratio {params.m[growth_ratio]} --width-over-lcrw {wildcards.w} "
        "--nu {params.nu} --states {input.states} --family {wildcards.family} "
        "--members {input.members} --out {output.nc} --config {params.cfg:q} --json "
        "> {output.json}.tmp 2> {log} && mv {output.json}.tmp {output.json}"


# Which discretisation is the cheapest within the target after B1: every member of the
# configured families at the study's points against the reference family's extrapolation,
# error against run time (target `discretisation`, on demand)
rule discretisation_data:
    input:
        DISC_FILES,
    output:
        nc=f"{R}/accuracy/discretisation.nc",
        json=f"{R}/accuracy/discretisation.json",
    log:
        f"{R}/logs/discretisation.log",
    benchmark:
        f"{R}/benchmarks/discretisation.tsv"
    params:
        d=DISC,
        bar=f"--bar-family {DISC['bar_family']}" if DISC.get("bar_family") else "",
        cfg=json.dumps(
            {"scene": config["scene"], "discretisation": DISC}, sort_keys=True
        ),
    shell:
        "wrinkle discretisation-study --families {input} --reference {params.d[reference]} "
        "--target {params.d[target]} {params.bar} --out {output.nc} --config {params.cfg:q} "
        "--json "
        "> {output.json}.tmp 2> {log} && mv {output.json}.tmp {output.json}"


rule discretisation:
    input:
        rules.discretisation_data.output.nc,
    output:
        f"{R}/accuracy/discretisation.pdf",
        report(
            f"{R}/accuracy/discretisation.png",
            caption="../report/discretisation.rst",
            category="Accuracy studies",
        ),
    log:
        f"{R}/logs/discretisation_plot.log",
    benchmark:
        f"{R}/benchmarks/discretisation_plot.tsv"
    params:
        stem=stem,
    shell:
        "wrinkle plot discretisation {input} --stem {params.stem} > {log} 2>&1"
