"""The dataset of a refinement family's study (:func:`wrinkle.path.convergence.study`): per
observable bifurcation point and member, ``g_f``, mode, dofs and run time, the extrapolated
value with its bar and observed order, the branch verdicts (stable, unstable, tied), and the
other children's fates (:func:`wrinkle.path.convergence.other_children`); CF-style, over
``(point, member)``. And the search states' families (:mod:`wrinkle.path.state_family`): a
member's kept states (:func:`member_dataset`) and the study's stretch ends per state and
member (:func:`states_dataset`)."""

from __future__ import annotations

import numpy as np

from wrinkle.datasets import number, variable
from wrinkle.path.patterns import TIED


def to_dataset(res: dict):
    """The study as a CF-style dataset over ``(point, member)``."""
    import numpy as np
    import xarray as xr

    pts = res["points"]
    labels = [m["label"] for m in res["members"]]
    n = len(labels)
    g = np.array([[number(x) for x in p["g_f"]] for p in pts], float).reshape(len(pts), n)
    code = {None: -1, TIED: -2}
    stable = np.array(
        [[code[s] if s in code else int(s) for s in b["stable"]] for b in res["branches"]],
        np.int8,
    ).reshape(len(pts), n)
    modes = np.array([[str(m) for m in p["mode"]] for p in pts], dtype=object).reshape(len(pts), n)
    ds = xr.Dataset(
        {
            "g_f": variable(("point", "member"), g, "1", "pinpointed film growth g_f"),
            "mode": variable(("point", "member"), modes, "1", "eigenmode named by the member"),
            "g_f_extrapolated": variable(
                ("point",), [number(p["g_f_extrapolated"]) for p in pts], "1", "extrapolated g_f"
            ),
            "error_bar": variable(
                ("point",), [number(p["error_bar"]) for p in pts], "1", "relative error bar of g_f"
            ),
            "observed_order": variable(
                ("point",),
                [number(p["observed_order"]) for p in pts],
                "1",
                "observed order in the family's refinement parameter",
            ),
            "mode_agrees": variable(
                ("point",),
                np.array([int(p["mode_agrees"]) for p in pts], np.int8),
                "1",
                "every member named the same mode",
                flag_values="0 1",
                flag_meanings="no yes",
            ),
            "stable_branch": variable(
                ("point", "member"),
                stable,
                "1",
                "stability of the branch born at the point",
                flag_values="-2 -1 0 1",
                flag_meanings="tied not_reached unstable stable",
            ),
            "contraction": variable(
                ("point",),
                [number(p["contraction"]) for p in pts],
                "1",
                "contraction d2/d1 of the differences between members",
            ),
            "asymptotic": variable(
                ("point",),
                np.array([int(p["asymptotic"]) for p in pts], np.int8),
                "1",
                "family in its asymptotic range (0 < contraction < 1)",
                flag_values="0 1",
                flag_meanings="no yes",
            ),
            "verdict": variable(
                ("point",),
                [b["verdict"] for b in res["branches"]],
                "1",
                "stability verdict of the two finest members (unresolved where they differ)",
            ),
            "dofs": variable(("member",), [m["dofs"] for m in res["members"]], "1", "dofs"),
            "runtime": variable(
                ("member",), [m["runtime_s"] for m in res["members"]], "s", "exploration run time"
            ),
            "refinement_value": variable(
                ("member",), [m["value"] for m in res["members"]], "1", "refinement parameter"
            ),
            "element_degree": variable(
                ("member",), [m["degree"] for m in res["members"]], "1", "FE element degree p"
            ),
        },
        coords={
            "point": (
                "point",
                [p["name"] for p in pts],
                {"long_name": "bifurcation point", "units": "1"},
            ),
            "member": ("member", labels, {"long_name": "discretisation", "units": "1"}),
        },
    )
    oc = res.get("other_children") or []
    if oc:
        ds = ds.merge(_other_children_dataset(oc, labels))
    ds.attrs.update(
        title=f"FE refinement family {res['family']!r} at one bilayer point",
        family=res["family"],
        refines=res["refines"],
        mu_ratio=res["mu_ratio"],
        growth_ratio=res["growth_ratio"],
        nu=res["nu"],
        width_over_lcrw=res["width_over_lcrw"],
        depth_over_lcrw=res["depth_over_lcrw"],
    )
    return ds


def _other_children_dataset(oc, labels):
    """The tie children's states (:func:`other_children`) over ``(other_child, member)``,
    their ends over ``(other_child, state, member)`` (NaN where a member has fewer)."""
    import numpy as np
    import xarray as xr

    n, m = len(labels), len(oc)
    k = max([len(c["ends"]) for c in oc] + [1])
    end = np.full((m, k, n), np.nan)
    end_ext, end_bar = np.full((m, k), np.nan), np.full((m, k), np.nan)
    end_mode = np.full((m, k), "", dtype=object)
    for i, c in enumerate(oc):
        for j, e in enumerate(c["ends"]):
            end[i, j] = [number(x) for x in e["g_f"]]
            end_ext[i, j], end_bar[i, j] = number(e["g_f_extrapolated"]), number(e["error_bar"])
            end_mode[i, j] = e["end_mode"]
    none = {"g_f": [None] * n, "g_f_extrapolated": None, "error_bar": None}
    last = [c.get("range_end") or none for c in oc]
    dims = ("other_child", "member")
    return xr.Dataset(
        {
            "onset_g_f": variable(
                dims,
                np.array([[number(x) for x in c["g_f"]] for c in oc], float).reshape(m, n),
                "1",
                "g_f where the other stable child loses stability (the states' onset)",
            ),
            "onset_mode": variable(
                dims,
                np.array([[str(x) for x in c["mode"]] for c in oc], dtype=object).reshape(m, n),
                "1",
                "eigenmode there, named by the member",
            ),
            "onset_g_f_extrapolated": variable(
                ("other_child",),
                [number(c["g_f_extrapolated"]) for c in oc],
                "1",
                "extrapolated onset g_f",
            ),
            "onset_error_bar": variable(
                ("other_child",),
                [number(c["error_bar"]) for c in oc],
                "1",
                "relative error bar of the onset g_f",
            ),
            "state_stable": variable(
                dims,
                np.array(
                    [[-1 if f is None else int(f) for f in c["stable"]] for c in oc], np.int8
                ).reshape(m, n),
                "1",
                "a stable branch born at the onset",
                flag_values="-1 0 1",
                flag_meanings="no_verdict unstable stable",
            ),
            "state_verdict": variable(
                ("other_child",),
                [c["verdict"] for c in oc],
                "1",
                "stability verdict of the two finest members (unresolved where they differ)",
            ),
            "end_g_f": variable(
                ("other_child", "state", "member"),
                end,
                "1",
                "g_f where the state loses stability (the end of its stable range)",
            ),
            "end_mode": variable(
                ("other_child", "state"),
                end_mode,
                "1",
                "eigenmode where the state loses stability (the states matched by it)",
            ),
            "range_end_g_f": variable(
                dims,
                np.array([[number(x) for x in e["g_f"]] for e in last], float).reshape(m, n),
                "1",
                "g_f where the last of the states born at the onset loses stability",
            ),
            "range_end_g_f_extrapolated": variable(
                ("other_child",),
                [number(e["g_f_extrapolated"]) for e in last],
                "1",
                "extrapolated end of the states' stable range",
            ),
            "range_end_error_bar": variable(
                ("other_child",),
                [number(e["error_bar"]) for e in last],
                "1",
                "relative error bar of the end of the states' stable range",
            ),
            "end_g_f_extrapolated": variable(
                ("other_child", "state"), end_ext, "1", "extrapolated end g_f"
            ),
            "end_error_bar": variable(
                ("other_child", "state"), end_bar, "1", "relative error bar of the end g_f"
            ),
        },
        coords={
            "other_child": (
                "other_child",
                [c["name"] for c in oc],
                {"long_name": "the other stable child of a bifurcation point", "units": "1"},
            ),
            "state": (
                "state",
                np.arange(1, k + 1),
                {"long_name": "state born at the onset (by its end's eigenmode)", "units": "1"},
            ),
        },
    )


# --- the search states' families (wrinkle.path.state_family)


def member_dataset(run, kept, model, prob):
    """A member run's states found with the search's pattern, each at the stable point its
    follow started from (:func:`follow_state` ``keep``), as nodal displacements on the
    member's node grid: the next member's seeds (:func:`seed_states`)."""
    import xarray as xr

    m = model
    grid = (m.mesh.y.size, m.mesh.x.size, 2)
    finds = sorted(kept)
    U = np.zeros((len(finds), *grid))
    for n, k in enumerate(finds):
        U[n] = m.full_displacement(prob.to_u(kept[k][1])).reshape(grid)
    by_find = {s["find"]: s for s in run["states"]}
    deg = {"element_degree": m.degree}
    ds = xr.Dataset(
        {
            "state_g": variable(("find",), [kept[k][0] for k in finds], "1", "g_f of the state"),
            "state_u": (
                ("find", "node_row", "node_col", "component"),
                U,
                {"units": "1", "long_name": "state: nodal displacement / h_f", **deg},
            ),
            "pattern": variable(
                ("find",), [by_find[k]["pattern"] for k in finds], "1", "search's pattern"
            ),
            "node_x": variable(("node_col",), m.mesh.x, "1", "node column X1 / h_f"),
            "node_y": variable(("node_row",), m.mesh.y, "1", "node row X2 / h_f"),
        },
        coords={"find": ("find", np.array(finds, int), {"units": "1", "long_name": "search find"})},
    )
    ds.attrs.update(
        title="a member's followed search states (seeds of the next member)",
        member=run["member"]["label"],
        source=str(run["source"]["path"]),
    )
    return ds


def states_dataset(res: dict):
    """The study as a CF-style dataset over ``(state, member)``."""
    import xarray as xr

    st = res["states"]
    labels = [m["label"] for m in res["members"]]

    def per_member(rows, long_name):
        """A text variable over (state, member) from one list per state."""
        text = np.array([[str(v) for v in r] for r in rows], dtype=object)
        return variable(("state", "member"), text.reshape(len(st), len(labels)), "1", long_name)

    data = {}
    for end, word in (("from", "start"), ("to", "end")):
        q = [s[end] for s in st]
        data[f"g_f_{end}"] = variable(
            ("state", "member"),
            np.array([[number(x) for x in e["g_f"]] for e in q]).reshape(len(st), len(labels)),
            "1",
            f"g_f at the {word} of the state's stable stretch",
        )
        data[f"{end}_kind"] = per_member(
            [e["kind"] for e in q],
            f"what the stretch's {word} is (limit, bifurcation, turn, or why not reached)",
        )
        for key, long in (
            ("g_f_extrapolated", f"extrapolated g_f at the stretch's {word}"),
            (
                "g_f_value",
                f"g_f at the stretch's {word} with the error bar: the extrapolated one, or "
                "a pair's finer member's",
            ),
            ("error_bar", f"relative error bar of the stretch's {word}"),
            ("observed_order", f"observed order of the stretch's {word}"),
            ("contraction", f"contraction d2/d1 of the {word}'s differences"),
        ):
            data[f"{end}_{key}"] = variable(("state",), [number(e.get(key)) for e in q], "1", long)
        data[f"search_g_f_{end}"] = variable(
            ("state",),
            [number(s[f"search_g_f_{end}"]) for s in st],
            "1",
            f"g_f at the {word} of the stretch on the search's mesh (continuation steps)",
        )
    data["pattern"] = variable(("state",), [s["pattern"] for s in st], "1", "search's pattern")
    data["member_pattern"] = per_member(
        [s["member_pattern"] for s in st], "pattern on the member's stable stretch"
    )
    data["member_start"] = per_member(
        [s["member_start"] for s in st],
        "where the member's follow started (seed: the previous member's state; search)",
    )
    data["verdict"] = variable(
        ("state",), [s["verdict"] for s in st], "1", "stable somewhere: two finest members"
    )
    data["dofs"] = variable(("member",), [m["dofs"] for m in res["members"]], "1", "dofs")
    data["runtime"] = variable(
        ("member",), [m["runtime_s"] for m in res["members"]], "s", "member run time"
    )
    ds = xr.Dataset(
        data,
        coords={
            "state": ("state", [s["shape"] for s in st], {"long_name": "search", "units": "1"}),
            "member": ("member", labels, {"long_name": "discretisation", "units": "1"}),
        },
    )
    ds.attrs.update(
        title="the search's stable states followed on a refinement family",
        family=res["family"],
        refines=res["refines"],
        mu_ratio=res["mu_ratio"],
        growth_ratio=res["growth_ratio"],
        width_over_lcrw=res["width_over_lcrw"],
        source=str(res["source"]["path"]),
    )
    return ds
