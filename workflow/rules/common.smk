# Helpers and the parameter lists the rules expand over, all from the config: one place,
# no rules here (the rule files hold only rules).
import json
import os

from wrinkle.fe.families import CANONICAL, FAMILIES, MEMBERS
from wrinkle.verify.figures import FIGURES, slug

R = f"results/{config['scene']}"

# One thread per job unless the caller says otherwise: `-c2` runs two jobs side by side, and
# two jobs with two numba/BLAS threads each oversubscribe the two cores (measured: searches ran
# at 58 % of a core). Rules that parallelise do it with worker processes (--workers {threads}).
for _var in (
    "NUMBA_NUM_THREADS",
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
):
    os.environ.setdefault(_var, "1")


def num(x):
    """Wildcard spelling of a parameter value (2.5 -> '2.5', 10.0 -> '10'): the one canonical
    format, which the wildcard constraints (workflow/Snakefile) enforce."""
    return f"{float(x):g}"


def cfg_json(*keys):
    """The resolved config sections a rule depends on, as JSON for provenance."""
    sub = {"scene": config["scene"], "nu": config["nu"]}
    for k in keys:
        sub[k] = config[k]
    return json.dumps(sub, sort_keys=True)


def figure_report(figure, caption, group=None):
    """A figure's PNG in the report, grouped with its report rows (rule ``figure_rows``)
    under the paper figure or study it belongs to (or ``group``)."""
    key = group or next(f.key for f in FIGURES if f.figure == figure)
    return report(
        f"{R}/figures/{figure}.png",
        caption=caption,
        category="Figures",
        subcategory=key,
        labels={"figure": key, "shows": "figure"},
    )


def stem(wc, output):
    """A figure rule's output path without its extension (``--stem`` of ``wrinkle plot``)."""
    return str(output[0]).rsplit(".", 1)[0]


# --- from analytic.smk
FIG4_MU = [num(p["mu_ratio"]) for p in config["fig4"]["panels"]]
FIG5_MU = num(config["fig5"]["mu_ratio"])
FIG5_RG = [num(r) for r in config["fig5"]["growth_ratios"]]


def fig4_panel(wc):
    for p in config["fig4"]["panels"]:
        if num(p["mu_ratio"]) == wc.mu:
            return p
    raise ValueError(f"mu_ratio~{wc.mu} is not a fig4 panel of scene {config['scene']}")


# --- from fe.smk
FE_FIG3 = [num(m) for m in config["fe"]["fig3_mu_ratios"]]
FE_FIG4 = [
    (num(p["mu_ratio"]), num(r))
    for p in config["fe"]["fig4"]
    for r in p["growth_ratios"]
]


def fe_width_file(mu, rg):
    return f"{R}/fe/width/mu_ratio~{mu}/growth_ratio~{rg}.nc"


# --- from path.smk
PATH_CFG = config["path"]
# the explorations' discretisation, and its 16-node mesh level where it is one (the path
# accuracy study's ladder; None for the production's p = 5 mesh off the ladder)
PATH_MEMBER = MEMBERS[PATH_CFG["discretisation"]]
PATH_LEVEL = PATH_MEMBER.to_dict()["mesh_level"] if PATH_MEMBER.degree == 3 else None
W4 = num(PATH_CFG["width_over_lcrw"])
UNIFORM_RG = num(PATH_CFG["uniform"]["growth_ratio"])
UNIFORM = [num(m) for m in PATH_CFG["uniform"]["mu_ratios"]]
DIFF = PATH_CFG["differential"]
DIFF_RUNS = [(num(p["mu_ratio"]), num(r)) for p in DIFF for r in p["growth_ratios"]]
DIFF_ANALYTIC = [
    f"{num(p['mu_ratio'])}:{num(r)}" for p in DIFF for r in p["analytic_growth_ratios"]
]
GRID_CFG = PATH_CFG.get("grid") or {"mu_ratios": [], "growth_ratios": []}
GRID_RUNS = [
    (num(m), num(r)) for m in GRID_CFG["mu_ratios"] for r in GRID_CFG["growth_ratios"]
]
FIG7_PATHS = [num(m) for m in PATH_CFG["fig7_paths"]]
FIG7_MODES = num(PATH_CFG["fig7_modes"])
# runs listed for the verification report (uniform growth, L = 4 L_crw)
PATH_RUNS = [(m, UNIFORM_RG, W4) for m in UNIFORM]


def path_file(mu, rg, w, ext):
    return f"{R}/path/mu_ratio~{mu}/growth_ratio~{rg}/width~{w}.{ext}"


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


# Fig 9: stable states off the natural loading path and modal nudging (Sec. 5.3).
MULTI = config["multistability"]
MULTI_W = [num(w) for w in MULTI["widths"]]
BLOCH = config["bloch"]
BLOCH_POINTS = [(num(p["mu_ratio"]), num(p["growth_ratio"])) for p in BLOCH["points"]]
BLOCH_FILES = [f"{R}/bloch/mu_ratio~{m}/growth_ratio~{r}.nc" for m, r in BLOCH_POINTS]
# the FE first loss: an h-ladder of 16-node meshes ("3", ...) at every width, and a p-family
# on the coarsest of them ("3p4", "3p5", "3p6") with fe_degrees at the widths fe_degree_widths
# and fe_degrees_elsewhere (or the point's own fe_degrees_elsewhere) at the others


def bloch_fe_meshes(point, w):
    """The discretisations of the FE first loss at width ``w``: ``fe_meshes`` (16-node levels
    ``K`` or catalogue labels) and the degrees on the coarsest level ``K`` (``KpN``)."""
    meshes = [str(k) for k in BLOCH.get("fe_meshes", [])]
    levels = [int(k) for k in meshes if k.isdigit()]
    if w in [num(x) for x in BLOCH.get("fe_degree_widths", [])]:
        degrees = BLOCH.get("fe_degrees", [])
    else:
        degrees = point.get(
            "fe_degrees_elsewhere", BLOCH.get("fe_degrees_elsewhere", [])
        )
    return meshes + ([f"{min(levels)}p{p}" for p in degrees] if levels else [])


def bloch_fe_file(mu, rg, w, k):
    """The run of the FE first loss at a Bloch point: the scene's own exploration where it
    ran this point, width and discretisation (its bars included), else rule bloch_fe's.
    """
    explored = (mu, rg, w) in PATH_RUNS or (w == W4 and (mu, rg) in DIFF_RUNS)
    if explored and k == PATH_CFG["discretisation"]:
        return path_file(mu, rg, w, "json")
    return f"{R}/bloch/fe/mu_ratio~{mu}/growth_ratio~{rg}/width~{w}/mesh~{k}.json"


def bloch_fe_option(token):
    """``wrinkle path``'s discretisation options of a bloch_fe run: ``K`` (16-node level),
    ``KpN`` (level K, degree N) or a catalogue label (with its bar member where it has one).
    """
    level, _, degree = token.partition("p")
    if level.isdigit() and (degree.isdigit() or not degree):
        return f"--mesh {level} --degree {degree or 3}"
    return f"--discretisation {token}"


def bloch_fe_degree(token):
    """The element degree of a bloch_fe run's discretisation (``K``, ``KpN`` or a label)."""
    if token in MEMBERS:
        return MEMBERS[token].degree
    return int(token.partition("p")[2] or 3)


BLOCH_FE_FILES = [
    bloch_fe_file(num(pt["mu_ratio"]), num(pt["growth_ratio"]), num(w), k)
    for pt in BLOCH["points"]
    for w in BLOCH.get("fe_widths", [])
    for k in bloch_fe_meshes(pt, num(w))
]
# FE refinement families at decisive points (target `convergence`, not in `all`)
CONV = config.get("convergence", {"points": [], "families": []})
CONV_FILES = [
    f"{R}/convergence/mu_ratio~{num(p['mu_ratio'])}/growth_ratio~{num(p['growth_ratio'])}/"
    f"width~{num(p['width'])}/family~{f}.nc"
    for p in CONV["points"]
    for f in CONV["families"] + CONV.get("on_demand_families", [])
]
# a family's members, each one job (rule convergence_member) named by the canonical label of
# its discretisation, so one run serves every family that has it (wave8 is 3p4)
CONV_MEMBERS = {
    name: [CANONICAL[m.label] for m in fam[1]] for name, fam in FAMILIES.items()
}
# with `in_report` the p families feed the verification report (and so the default target)
CONV_REPORT = (
    [f[: -len(".nc")] + ".json" for f in CONV_FILES if f.endswith("family~p.nc")]
    if CONV.get("in_report")
    else []
)
# with `on_demand_in_report` the on-demand families too (p6: the p family's bar one degree
# up; film, wave, depth: the error budget), about an hour more on 2 cores:
# `snakemake -c2 --configfile config/scenes/paper-on-demand.yaml`
CONV_ON_DEMAND = (
    [
        f[: -len(".nc")] + ".json"
        for f in CONV_FILES
        if any(f.endswith(f"family~{n}.nc") for n in CONV.get("on_demand_families", []))
    ]
    if CONV.get("on_demand_in_report")
    else []
)
# the discretisation study (target `discretisation`, on demand): the families' studies at its
# points, the reference's too (rules convergence_member, convergence_point)
DISC = config.get("discretisation", {"points": [], "families": [], "reference": "p6"})
DISC_FILES = [
    f"{R}/convergence/mu_ratio~{num(p['mu_ratio'])}/growth_ratio~{num(p['growth_ratio'])}/"
    f"width~{num(p['width'])}/family~{f}.json"
    for p in DISC["points"]
    for f in dict.fromkeys(DISC["families"] + [DISC["reference"]])
]
# Fig 9's families at each width: the states the ties' other children meet, followed to their
# loss of stability (--tie-states); in the report with `on_demand_in_report`
MS_CONV_POINTS = (
    {(num(MULTI["mu_ratio"]), num(MULTI["growth_ratio"]), w) for w in MULTI_W}
    if MULTI.get("families")
    else set()
)
MS_CONV_FILES = [
    f"{R}/convergence/mu_ratio~{mu}/growth_ratio~{rg}/width~{w}/family~{f}.nc"
    for mu, rg, w in sorted(MS_CONV_POINTS)
    for f in MULTI.get("families", [])
]
MS_CONV_REPORT = (
    [f[: -len(".nc")] + ".json" for f in MS_CONV_FILES]
    if CONV.get("on_demand_in_report")
    else []
)
# Fig 9's search states followed on the same families (wrinkle search-states): each state the
# scene's search kept, both ends of its stable stretch with an error bar; in the report with
# `on_demand_in_report`
MS_STATE_FILES = [
    f"{R}/convergence/multistability/width~{w}/states~{f}.nc"
    for w in (MULTI_W if MULTI.get("families") else [])
    for f in MULTI.get("families", [])
]
MS_STATE_REPORT = (
    [f[: -len(".nc")] + ".json" for f in MS_STATE_FILES]
    if CONV.get("on_demand_in_report")
    else []
)
# Fig 9's search states followed on the production and its bar member (family "bar"): every
# state's stable range with its own bar, in the default target (multistability.bar)
MS_BAR_FILES = [
    f"{R}/convergence/multistability/width~{w}/states~bar.nc"
    for w in (MULTI_W if MULTI.get("bar", "none") != "none" else [])
]
MS_BAR_FILES_JSON = [f[: -len(".nc")] + ".json" for f in MS_BAR_FILES]


def discretisation_option(token):
    """The ``wrinkle path`` option naming a check's discretisation: a 16-node mesh level
    ``K`` (``--mesh K``) or a catalogue label (``--discretisation LABEL``, without bars).
    """
    if str(token).isdigit():
        return f"--mesh {token}"
    return f"--discretisation {token} --bar none"


def previous_member_states(wc):
    """The states of the family's previous member (its --seed): none for the first member."""
    members = CONV_MEMBERS[wc.family]
    k = members.index(wc.member)
    d = f"{R}/convergence/multistability/width~{wc.w}/states~{wc.family}"
    return {"seed": f"{d}/member~{members[k - 1]}.nc"} if k else {}


# what a search depends on (the checks on other meshes and the families are separate jobs)
MULTI_RUN = {
    k: v
    for k, v in MULTI.items()
    if k not in ("check_meshes", "check_searches", "check_deflation", "families")
}


def search_layouts(w):
    """The further dent layouts of the search at width ``w`` (its config entries)."""
    return [lay["dents"] for lay in MULTI.get("layouts", []) if num(lay["width"]) == w]


def search_part_names(w):
    """The parts of the search at width ``w``: one per dent layout, one per group of the
    deflated searches' seeds."""
    from wrinkle.path.multistability import search_parts

    return search_parts(
        float(w),
        MULTI["blocks"],
        search_layouts(w),
        MULTI["method"],
        MULTI["deflation_parts"],
    )


def search_options(wc):
    """The options every part of the search at width ``wc.w`` and their merge share (the
    width itself aside)."""
    m = MULTI_RUN
    return " ".join(
        [
            f"--mu-ratio {num(m['mu_ratio'])} --growth-ratio {num(m['growth_ratio'])}",
            f"--nu {config['nu']} --discretisation {m['discretisation']}",
            "--blocks " + " ".join(num(b) for b in m["blocks"]),
            *(
                "--layout " + ",".join(num(x) for x in lay)
                for lay in search_layouts(wc.w)
            ),
            f"--method {m['method']}",
            "--deflation-at " + " ".join(num(t) for t in m["deflation_at"]),
            f"--deflation-modes {m['deflation_modes']}",
            f"--deflation-parts {m['deflation_parts']} --delta {num(m['delta'])}",
            "--nudge " + " ".join(num(d) for d in m["nudge"]),
        ]
    )


def multistability_search_check_files():
    """Fig 9 searches repeated on another mesh for some dent spacings (rule below), for the
    scene's Fig 9 widths only (a scene without Fig 9 runs none)."""
    return [
        f"{R}/accuracy/multistability_check/width~{num(c['width'])}/mesh~{c['mesh']}/"
        f"blocks~{'-'.join(num(b) for b in c['blocks'])}.json"
        for c in MULTI.get("check_searches", [])
        if num(c["width"]) in MULTI_W
    ] + [
        f"{R}/accuracy/multistability_check/width~{w}/mesh~{k}/deflation.json"
        for w in MULTI_W
        for k in MULTI.get("check_deflation", [])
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
        if num(c["width"]) == wc.w
        and c["mesh"] == int(wc.mesh)
        and "-".join(num(b) for b in c["blocks"]) == wc.blocks
        for lay in c.get("layouts", [])
    )
