"""Every user-facing quantity's type and range, declared once.

The CLI builds its argument converters from :data:`QUANTITIES` (:func:`converter`), and the
config schema's ``$defs`` of the same names are replaced by :func:`schema_defs` when the
config is validated (:mod:`wrinkle.config`), so an option and its config field cannot drift.
A refusal is one line naming the option (or the config field) and the allowed range.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass

from wrinkle.fe.element import DEGREES
from wrinkle.fe.mesh import LEVELS


@dataclass(frozen=True)
class Quantity:
    """A number with a range: ``kind`` ``"number"`` or ``"integer"``; bounds ``lo``/``hi``
    (None: unbounded), open or closed."""

    kind: str
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    help: str = ""

    def range_text(self) -> str:
        lb = "(" if self.lo_open else "["
        rb = ")" if self.hi_open else "]"
        lo = "-inf" if self.lo is None else f"{self.lo:g}"
        hi = "inf" if self.hi is None else f"{self.hi:g}"
        return f"{lb}{lo}, {hi}{rb}"

    def why_not(self, x) -> str | None:
        """Why ``x`` is refused (None if it is allowed): not a number, not finite, not an
        integer where one is needed, or out of range."""
        if isinstance(x, bool) or not isinstance(x, int | float):
            return f"must be {'an integer' if self.kind == 'integer' else 'a number'}, got {x!r}"
        if not math.isfinite(x):
            return f"must be a finite number, got {x!r}"
        if self.kind == "integer" and x != int(x):
            return f"must be an integer, got {x!r}"
        bad = False
        if self.lo is not None:
            bad |= x <= self.lo if self.lo_open else x < self.lo
        if self.hi is not None:
            bad |= x >= self.hi if self.hi_open else x > self.hi
        return f"must lie in {self.range_text()}, got {x!r}" if bad else None

    def schema(self) -> dict:
        """JSON-schema fragment (finiteness is checked separately: NaN passes bounds)."""
        s = {"type": self.kind, "description": self.help}
        for key, bound, is_open in (
            ("Minimum", self.lo, self.lo_open),
            ("Maximum", self.hi, self.hi_open),
        ):
            if bound is not None:
                s[("exclusive" + key) if is_open else key.lower()] = bound
        return s


MAX_LEVEL = max(LEVELS)

#: the declarations (a name used by the CLI and as a config-schema ``$defs`` entry)
QUANTITIES = {
    "nu": Quantity("number", -1.0, 0.5, True, True, "Poisson ratio of film and substrate"),
    "mu_ratio": Quantity("number", 0.0, 1e4, True, False, "stiffness ratio mu_f/mu_s"),
    "growth_ratio": Quantity("number", 0.0, 1e3, False, False, "growth ratio g_s/g_f"),
    "positive": Quantity("number", 0.0, None, True, False, "a positive number"),
    "mesh_level": Quantity("integer", 0, MAX_LEVEL, help="FE mesh level (fe.mesh.LEVELS)"),
    "element_degree": Quantity(
        "integer", DEGREES[0], DEGREES[-1], help="FE element degree p (fe.element.DEGREES)"
    ),
    "count": Quantity("integer", 2, 100_000, help="number of points of a sweep"),
    "workers": Quantity("integer", 1, 64, help="worker processes"),
    "q_points": Quantity("integer", 1, 256, help="Bloch numbers q/k = j/(2n), j = 1..n"),
    "modes": Quantity("integer", 1, 50, help="flat-path bifurcation points to locate"),
    "max_depth": Quantity("integer", 1, 20, help="bifurcation points to switch at"),
    "max_steps": Quantity("integer", 1, 100_000, help="continuation steps per branch"),
    "width_over_lcrw": Quantity("number", 0.25, 16.0, help="model width L / L_crw"),
    "depth_over_lcrw": Quantity("number", 1.0, 200.0, help="substrate depth / L_crw"),
    "length": Quantity("number", 0.0, 1e4, True, False, "model width L / h_f"),
    "depth": Quantity("number", 0.0, 1e5, True, False, "substrate depth h_s / h_f"),
    "delta": Quantity("number", 0.0, 0.5, True, False, "relative offset or dent traction / mu_s"),
    "block": Quantity("number", 1.0, 40.0, help="dent spacing in wavelengths"),
    "stretch_fraction": Quantity(
        "number", 0.0, 3.0, help="growth along a stable stretch, from its start (0.5: g*)"
    ),
    "soft_modes": Quantity("integer", 1, 20, help="softest eigenvectors seeding a search"),
    "seed_groups": Quantity(
        "integer", 1, 64, help="jobs the deflated searches' seeds are dealt over"
    ),
}


def converter(name, flag):
    """An argparse ``type`` for quantity ``name`` (``flag``: the option it serves; argparse
    names it in the refusal)."""
    q = QUANTITIES[name]

    def conv(text):
        try:
            x = int(text) if q.kind == "integer" else float(text)
        except ValueError:
            kind = "an integer" if q.kind == "integer" else "a number"
            raise argparse.ArgumentTypeError(f"must be {kind}, got {text!r}") from None
        why = q.why_not(x)
        if why:  # argparse prefixes "argument <flag>: "
            raise argparse.ArgumentTypeError(why)
        return x

    conv.__name__ = name  # argparse names the type in its messages
    return conv


@dataclass(frozen=True)
class Option:
    """One command-line argument, declared once: its ``flag`` (``--mu-ratio``, or a positional
    name), the declared quantity that types and range-checks it (None: a string, or the
    ``type`` among the argparse keywords ``kw``)."""

    flag: str
    quantity: str | None = None
    kw: tuple = ()

    def but(self, **kw) -> Option:
        """The same option with some argparse keywords replaced (``required=False, ...``)."""
        return Option(self.flag, self.quantity, tuple({**dict(self.kw), **kw}.items()))

    def add_to(self, parser) -> None:
        kw = dict(self.kw)
        if self.quantity is not None:
            kw["type"] = converter(self.quantity, self.flag)
        parser.add_argument(self.flag, **kw)


def option(flag, quantity=None, **kw) -> Option:
    """``option("--mesh", "mesh_level", default=None)``: see :class:`Option`."""
    if quantity is not None and quantity not in QUANTITIES:
        raise KeyError(f"{flag}: no declared quantity {quantity!r}")
    return Option(flag, quantity, tuple(kw.items()))


def schema_defs() -> dict:
    """The ``$defs`` of the config schema generated from the declarations (and the names of
    the FE refinement families, :data:`wrinkle.fe.families.FAMILIES`)."""
    from wrinkle.fe.families import FAMILIES, MEMBERS

    defs = {name: q.schema() for name, q in QUANTITIES.items()}
    defs["refinement_family"] = {
        "enum": list(FAMILIES),
        "description": "FE refinement family (wrinkle convergence --family)",
    }
    defs["discretisation"] = {
        "enum": list(MEMBERS),
        "description": "a named FE discretisation (mesh and element degree; --discretisation)",
    }
    return defs
