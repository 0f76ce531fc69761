"""The bilayer's parameters as one frozen object: mu_f/mu_s, g_s/g_f and nu, validated once.

Lengths are in units of the film thickness ``h_f`` and moduli in units of the film's shear
modulus ``mu_f``, so the film has ``mu = 1`` and the substrate ``mu = r_m = mu_s/mu_f``; both
layers share the Poisson ratio ``nu`` and the plane-strain Lame constant
``lambda = 2 mu nu / (1 - 2 nu)`` (:func:`wrinkle.material.lame_lambda`). The film grows by
``g_f``, the substrate by ``r_g g_f``.

Every stage (analytic, weakly nonlinear, FE, Bloch, path) takes a :class:`Bilayer` built at
the boundary (the CLI, the config) instead of three loose scalars; the ranges are those
declared in :data:`wrinkle.options.QUANTITIES`, so an option, a config field and a library
call refuse the same values with the same line.

>>> b = Bilayer(10.0, 1.0)
>>> b.r_m, round(b.lam_f, 6)
(0.1, 49.0)
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from wrinkle.errors import InputError
from wrinkle.material import lame_lambda
from wrinkle.options import QUANTITIES


@dataclass(frozen=True)
class Bilayer:
    """``mu_ratio = mu_f/mu_s``, ``growth_ratio = r_g = g_s/g_f``, Poisson ratio ``nu``."""

    mu_ratio: float
    growth_ratio: float
    nu: float = 0.49

    def __post_init__(self):
        for name in ("mu_ratio", "growth_ratio", "nu"):
            value = getattr(self, name)
            why = QUANTITIES[name].why_not(value)
            if why:
                raise InputError(f"{name} ({QUANTITIES[name].help}) {why}")
            object.__setattr__(self, name, float(value))

    @property
    def r_m(self) -> float:
        """Substrate shear modulus over the film's, ``mu_s/mu_f = 1/mu_ratio``."""
        return 1.0 / self.mu_ratio

    @cached_property
    def lam_f(self) -> float:
        """Film Lame constant ``lambda_f / mu_f``."""
        return lame_lambda(1.0, self.nu)

    @cached_property
    def lam_s(self) -> float:
        """Substrate Lame constant ``lambda_s / mu_f``."""
        return lame_lambda(self.r_m, self.nu)

    def but(self, **changes) -> Bilayer:
        """The same bilayer with some parameters changed (validated again)."""
        return Bilayer(**{**self.as_dict(), **changes})

    def as_dict(self) -> dict:
        return {"mu_ratio": self.mu_ratio, "growth_ratio": self.growth_ratio, "nu": self.nu}
