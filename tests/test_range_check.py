"""The one range check (``_coerce.interval``): monte_carlo's ranges and a robustness study's
uncertainties refuse the same bad ranges with the same message, naming the field as each
caller writes it."""

from __future__ import annotations

import math

import frsmc
import pytest
from frsmc.errors import ConfigError
from frsmc.paper import paper_steering
from frsmc.vehicles import VehicleUncertainty

BAD = [
    ((1.0,), "expected a range (lo, hi) of two numbers"),
    ((1.0, 2.0, 3.0), "expected a range (lo, hi) of two numbers"),
    ("ab", "expected a range (lo, hi) of two numbers"),
    ((2.0, 1.0), "expected finite lo <= hi, got (2.0, 1.0)"),
    ((0.0, math.nan), "expected finite lo <= hi"),
    ((-math.inf, 1.0), "expected finite lo <= hi"),
    ((-1e308, 1e308), "the width hi - lo overflows a float"),
]


@pytest.mark.parametrize(("value", "message"), BAD)
def test_monte_carlo_names_the_range_it_refuses(value: object, message: str) -> None:
    with pytest.raises(ConfigError, match=r"^ranges\.eta: ") as info:
        frsmc.monte_carlo(paper_steering, 2, ranges={"eta": value}, seed=1)
    assert message in str(info.value)
    assert info.value.field == "ranges.eta"


@pytest.mark.parametrize(("value", "message"), BAD)
def test_an_uncertainty_names_the_range_it_refuses(value: object, message: str) -> None:
    with pytest.raises(ConfigError, match=r"^stern_lift: ") as info:
        VehicleUncertainty(stern_lift=value)  # type: ignore[arg-type]
    assert message in str(info.value)
    assert info.value.field == "stern_lift"


def test_a_good_range_is_taken_as_two_floats() -> None:
    u = VehicleUncertainty(speed=(1, 2))
    assert u.speed == (1, 2)
    result = frsmc.monte_carlo(paper_steering, 2, ranges={"eta": (1.5, 2.5)}, seed=3)
    drawn = result.parameters["eta"]
    assert all(1.5 <= d <= 2.5 for d in drawn)
