"""The bilayer parameter object: validated once against the declared ranges, frozen, derived
Lame constants equal to the material law's."""

import dataclasses
import math

import pytest

from wrinkle.bilayer import Bilayer
from wrinkle.errors import InputError
from wrinkle.material import lame_lambda
from wrinkle.options import QUANTITIES


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"mu_ratio": 0.0}, "mu_ratio"),
        ({"mu_ratio": 2e4}, "mu_ratio"),
        ({"mu_ratio": math.nan}, "mu_ratio"),
        ({"growth_ratio": -0.1}, "growth_ratio"),
        ({"growth_ratio": math.inf}, "growth_ratio"),
        ({"nu": 0.5}, "nu"),
        ({"nu": -1.0}, "nu"),
        ({"nu": "0.3"}, "nu"),
    ],
)
def test_a_bad_parameter_is_refused_naming_its_field(kw, field):
    args = {"mu_ratio": 10.0, "growth_ratio": 1.0, "nu": 0.49, **kw}
    with pytest.raises(InputError) as exc:
        Bilayer(**args)
    msg = str(exc.value)
    assert msg.startswith(field) and "\n" not in msg
    assert QUANTITIES[field].help in msg


def test_the_declared_range_ends_are_accepted_as_declared():
    Bilayer(QUANTITIES["mu_ratio"].hi, QUANTITIES["growth_ratio"].hi, 0.4999999)
    Bilayer(1e-6, QUANTITIES["growth_ratio"].lo, -0.9999999)


def test_derived_constants_are_the_material_laws():
    b = Bilayer(4.0, 2.0, 0.3)
    assert b.r_m == 0.25
    assert b.lam_f == lame_lambda(1.0, 0.3)
    assert b.lam_s == lame_lambda(0.25, 0.3)
    assert Bilayer(4, 2, 0.3).mu_ratio.__class__ is float  # integers become floats


def test_frozen_and_changed_by_copy():
    b = Bilayer(10.0, 1.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        b.nu = 0.3
    c = b.but(nu=0.3)
    assert (c.mu_ratio, c.growth_ratio, c.nu) == (10.0, 1.0, 0.3) and b.nu == 0.49
    with pytest.raises(InputError):
        b.but(growth_ratio=-1.0)
    assert b == Bilayer(10, 1, 0.49) and hash(b) == hash(Bilayer(10.0, 1.0))


def test_the_cli_passes_one_validated_object():
    from wrinkle import cli

    args = cli.parse(["critical", "--mu-ratio", "10", "--growth-ratio", "1"])
    assert args.bilayer == Bilayer(10.0, 1.0, 0.49)
    assert "bilayer" not in cli.vars_config(args)  # provenance stays plain JSON
