# Stage 4 (in progress): observable paths with branch switching (paper scene only).

PATH_RUNS = [(num(r["mu_ratio"]), num(r["growth_ratio"]), num(r["width_over_lcrw"]))
             for r in config["path"]["runs"]]


def path_file(mu, rg, w, ext):
    return f"{R}/path/mu_ratio~{mu}/growth_ratio~{rg}/width~{w}.{ext}"


rule path:
    output:
        nc=f"{R}/path/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}.nc",
        json=f"{R}/path/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}.json",
    params:
        nu=config["nu"],
        mesh=config["path"]["mesh"],
        cfg=cfg_json("path"),
    log:
        f"{R}/logs/path/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}.log",
    benchmark:
        f"{R}/benchmarks/path/mu_ratio~{{mu}}/growth_ratio~{{rg}}/width~{{w}}.tsv"
    shell:
        "wrinkle path --mu-ratio {wildcards.mu} --growth-ratio {wildcards.rg} "
        "--width-over-lcrw {wildcards.w} --nu {params.nu} --mesh {params.mesh} "
        "--out {output.nc} --config {params.cfg:q} --json > {output.json}.tmp 2> {log} "
        "&& mv {output.json}.tmp {output.json}"
