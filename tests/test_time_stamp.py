"""Header stamps from bus seconds: a time just below a whole second must not become a second early."""
import math

import pytest

from agent.core.msgs import Time


@pytest.mark.parametrize("t", [0.0, 1.5, 1.9999999999, 2.0, 41.99999999995, 1e6 + 0.25, 123.456789])
def test_from_sec_round_trips_within_a_nanosecond(t: float) -> None:
    stamp = Time.from_sec(t)
    assert 0 <= stamp.nanosec < 1_000_000_000
    assert math.isclose(stamp.to_sec(), t, abs_tol=2e-9)


def test_just_below_a_second_rounds_up_to_it() -> None:
    stamp = Time.from_sec(1.9999999999)
    assert (stamp.sec, stamp.nanosec) == (2, 0)
