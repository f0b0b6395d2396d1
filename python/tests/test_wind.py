"""Wind at the rail from Python (issue 25): the keys as `sweep` takes them, the yaw plane's
outputs, the take-off state with the yaw, and bad inputs as ValueError naming the key."""

from __future__ import annotations

import pytest

import tipoff

AERO = {"ref_area": 0.3, "c_n_alpha": 8.0, "cp_from_nose": 3.0}


def windy(**kw):
    """Table 1 on four modes a beam with a finned vehicle's aerodynamics in a 4 m/s wind from
    the left of a rail heading north (from the west)."""
    return tipoff.Params(n_v=4, n_g=4, aero=AERO, wind_speed=4.0, wind_from_deg=270.0, **kw)


def test_a_crosswind_turns_the_vehicle_right_and_the_state_carries_it():
    t = tipoff.takeoff(windy())
    assert t.psi_deg > 0 and t.psi_dot_deg > 0
    assert 0 < t.aoa_t_r_deg < 15 and t.aoa_yaw_t_r_deg > 0
    assert t.min_lateral_1 < 0  # the rear shoe pushes back to the left
    launch = tipoff.simulate(windy())
    state = launch.takeoff_state
    # RocketPy's yaw rate (w2) is the rigid-body yaw rate of the yaw plane.
    assert launch.rocketpy_initial_solution()[12] == state["yaw"]["psi_r_dot_rad_s"] > 0


def test_the_same_numbers_as_from_the_other_side_mirrored():
    left = tipoff.takeoff(windy())
    right = tipoff.takeoff(windy().replace(wind_from_deg=90.0))
    # Antisymmetric to round-off of the mirrored launches (1e-9 relative, as the solver's test).
    assert right.psi_deg == pytest.approx(-left.psi_deg, rel=1e-9)
    assert right.psi_dot_deg == pytest.approx(-left.psi_dot_deg, rel=1e-9)


def test_without_aerodynamics_the_wind_outputs_are_empty():
    t = tipoff.takeoff(tipoff.Params(n_v=4, n_g=4))
    assert t.psi_deg is None and t.aoa_t_r_deg is None


@pytest.mark.parametrize(
    "kw, key",
    [
        ({"wind_speed": 5.0}, "wind_speed"),
        ({"aero": {"ref_area": 0.3, "cp_from_nose": 3.0}}, "aero.c_n_alpha"),
        ({"aero": dict(AERO, cp_from_nose=9.0)}, "aero.cp_from_nose"),
        ({"aero": AERO, "wind_speed": -1.0}, "wind_speed"),
    ],
)
def test_bad_wind_inputs_are_value_errors_naming_the_key(kw, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        tipoff.takeoff(tipoff.Params(**kw))
