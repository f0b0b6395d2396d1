"""takeoff and simulate: the numbers of `sweep` bit for bit, the history, the RocketPy
hand-off, and every exception."""

from __future__ import annotations

import json
import math
import random
import re

import numpy as np
import pytest

import tipoff
from conftest import REPO, sets_study, sweep, table_rows


def random_designs(n, seed):
    """Designs around Table 1 (each value within +-20 % of its default, the shoe spacing and
    CG within the vehicle): a spread the paper's Section 4 covers, mostly in regime."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        d = rng.uniform(3.0, 3.7)
        out.append(
            {
                "e_v_i_v": 1.2e7 * rng.uniform(0.8, 1.2),
                "rho_v_a_v": 400.0 * rng.uniform(0.8, 1.2),
                "e_g_i_g": 1.2e7 * rng.uniform(0.8, 1.2),
                "rho_g_a_g": 150.0 * rng.uniform(0.8, 1.2),
                "l_g": rng.uniform(7.0, 10.0),
                "d": d,
                "r1_d": d * rng.uniform(0.5, 0.75),
                "theta_e": rng.uniform(0.3, 0.7),
                "p_max": 7.0e4 * rng.uniform(0.8, 1.2),
                "xi_v": rng.uniform(0.01, 0.05),
            }
        )
    return out


def test_case3_prints_what_sweep_launch_prints(tmp_path):
    v = tipoff.takeoff(tipoff.Params.case3()).theta_dot_deg
    out = sweep("launch", "studies/case3.toml", "--out", str(tmp_path / "h"))
    printed = re.search(r"pitch rate at t_R \(Eq\. 2\.28\)\s+(\S+) deg/s", out.stdout).group(1)
    assert f"{v:.3f}" == printed == "-27.836"  # README: -27.836 deg/s
    # The full number: the history's last sample (t_R) as sweep wrote it, in rad.
    with open(tmp_path / "h.json") as f:
        summary = json.load(f)["summary"]
    assert v == math.degrees(summary["at_t_r"]["theta_dot"])


def test_case3_and_random_designs_equal_the_study_table_bit_for_bit(tmp_path):
    designs = [{"model": "elastic_elastic"}] + random_designs(5, seed=21)
    study = sets_study(tmp_path / "s.toml", designs)
    sweep("run", str(study), "--out", str(tmp_path / "out"), "--quiet", check=False)
    rows = table_rows(tmp_path / "out")
    assert len(rows) == len(designs)
    ok = 0
    for d, row in zip(designs, rows):
        p = tipoff.Params(**d)
        if row["status"] != "ok":
            with pytest.raises((tipoff.SolveError, ValueError)):
                tipoff.takeoff(p)
            continue
        ok += 1
        s = tipoff.takeoff(p).to_dict()
        for name in tipoff.OUTPUTS:
            if name in row:
                assert s[name] == row[name], (name, s[name], row[name])
    assert ok >= 4, "most of these designs launch (in regime)"


def test_takeoff_has_every_output_as_an_attribute():
    s = tipoff.takeoff(tipoff.Params.case3())
    d = s.to_dict()
    assert list(d) == list(tipoff.OUTPUTS)
    for name in tipoff.OUTPUTS:
        assert getattr(s, name) == d[name]
    assert s.status == "ok" and isinstance(s.steps, int) and s.contact_pulled is False
    assert s.t_first_lift_off is None  # captive shoes never lift off
    with pytest.raises(AttributeError):
        s.theta


def test_simulate_history_and_summary():
    p = tipoff.Params.case3()
    launch = tipoff.simulate(p)
    assert launch.takeoff == tipoff.takeoff(p)  # simulate and takeoff: the same summary
    h = launch.history
    n = len(launch)
    assert n > 6000  # 1e-4 s grid to t_R = 0.6876 s, plus t_F and t_R
    for k, v in h.items():
        assert len(v) == n, k
    assert h["t"][-1] == launch.takeoff.t_r
    assert math.degrees(h["theta_dot"][-1]) == launch.takeoff.theta_dot_deg
    assert set(h["phase"]) == {"two_shoe", "tip_off"}
    assert h["rear_on"].dtype == bool and h["rear_on"].all()
    assert not h["front_on"][-1]
    assert np.all(np.diff(h["t"]) > 0)
    assert launch.events == []


def test_simulate_to_pandas():
    pd = pytest.importorskip("pandas")
    launch = tipoff.simulate(tipoff.Params.case3())
    df = launch.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == len(launch)
    assert df["theta"].iloc[-1] == launch.history["theta"][-1]
    assert list(launch.events_to_pandas().columns)[:3] == ["t", "shoe", "kind"]


def test_resting_shoes_report_their_events():
    # The Figs. 17-18 point M_r = R_r = 10 with resting shoes (README "Resting shoes": the
    # rear shoe lifts off there).
    p = tipoff.Params(shoes="resting", e_g_i_g=1.2e6, rho_g_a_g=20.0)
    launch = tipoff.simulate(p)
    s = launch.takeoff
    assert s.lift_offs >= 1 and s.t_first_lift_off is not None
    kinds = [e["kind"] for e in launch.events]
    assert kinds.count("lift_off") == s.lift_offs
    assert launch.events[0]["t"] == s.t_first_lift_off
    assert not launch.history["rear_on"].all()


def test_rocketpy_initial_solution_is_sweeps_takeoff_json(tmp_path):
    sweep("launch", "studies/motor_launch.toml", "--out", str(tmp_path / "h"))
    with open(tmp_path / "takeoff.json") as f:
        doc = json.load(f)
    # studies/motor_launch.toml: `thrust_curve = "../motors/progressive.eng"` and Table 1.
    keys = {"thrust_curve": REPO / "motors" / "progressive.eng"}
    launch = tipoff.simulate(tipoff.Params(**keys))
    init = launch.rocketpy_initial_solution()
    assert init == doc["rocketpy"]["initial_solution"]
    assert len(init) == 14 and init[0] == launch.takeoff.t_r
    assert launch.takeoff_state == doc


def test_out_of_regime_at_rest(tmp_path):
    # README "Using the library": a soft guideway sags out of the regime at rest.
    p = tipoff.Params(e_g_i_g=1e5)
    with pytest.raises(tipoff.OutOfRegime) as e:
        tipoff.takeoff(p)
    err = e.value
    assert isinstance(err, tipoff.SolveError)
    assert (err.check, err.beam, err.field, err.at) == ("slope", "guideway", "regime.max_slope", "static_equilibrium")
    assert err.limit == 0.15 and err.value > err.limit and err.t == 0.0
    assert err.takeoff is None  # a static equilibrium out of regime is not integrated
    f = tmp_path / "soft.toml"
    f.write_text("e_g_i_g = 1e5\n")
    # The same message from `sweep launch`: a finding (exit 0, no history), 1 with --strict.
    out = sweep("launch", str(f), "--out", str(tmp_path / "h"), check=False)
    assert out.returncode == 0 and f"{f}: {err}" in out.stderr
    out = sweep("launch", str(f), "--out", str(tmp_path / "h"), "--strict", check=False)
    assert out.returncode == 1 and f"{f}: {err}" in out.stderr
    assert not (tmp_path / "h").exists()


def test_out_of_regime_in_flight_keeps_the_values_computed_anyway():
    # results/guideway_length/table.csv, row 202: l_g = 10.7, EI02 is out of regime in tip-off.
    p = tipoff.Params(l_g=10.7, e_v_i_v=1.2e15, e_g_i_g=1.2e6)
    with pytest.raises(tipoff.OutOfRegime) as e:
        tipoff.takeoff(p)
    err = e.value
    assert err.at == "step" and err.phase == "tip_off" and 0.5 < err.t < 0.8
    assert err.x == pytest.approx(10.7, abs=1e-9)  # at the guideway's upper end (message: x = 10.70 m)
    assert set(err.takeoff) == set(tipoff.OUTPUTS)
    row = [r for r in (REPO / "results/guideway_length/table.csv").read_text().splitlines() if r.startswith("202,")][0]
    assert row.endswith(str(err))


def test_solve_error():
    with pytest.raises(tipoff.SolveError) as e:
        tipoff.takeoff(tipoff.Params(**{"solver.max_steps": 10}))
    assert not isinstance(e.value, tipoff.OutOfRegime)
    assert "max_steps" in str(e.value)


def test_a_design_that_does_not_rest_on_its_shoes_is_a_value_error():
    # crates/sweep/tests/resting.rs: the CG behind the front shoe on a soft, heavy guideway.
    p = tipoff.Params(
        e_v_i_v=8939226.384278798, rho_v_a_v=200.73919526779252, xi_v=0.07742708529767636,
        e_g_i_g=320560.50243332505, rho_g_a_g=1205.1160412000506, xi_g=0.07190999921190919,
        l_g=13.030584729953837, theta_e=0.5573258999634604, d=1.3853533177320334,
        t_b=0.08108388675543156, p_max=97970.16180685505, n_v=4, n_g=4,
        shoes={"rear": "resting", "front": "captive"}, r1_d=1.3476554039295918,
    )
    with pytest.raises(ValueError, match="does not rest on its shoes"):
        tipoff.takeoff(p)


def test_not_params_is_a_type_error():
    with pytest.raises(TypeError, match="tipoff.Params"):
        tipoff.takeoff({"l_g": 8.0})


def test_rocketpy_flight_starts_from_the_take_off_state():
    # With the real RocketPy, where it is installed (scripts/rocketpy_handoff.py's checks, in
    # short): a Flight given our initial_solution starts from it, bit for bit.
    rocketpy = pytest.importorskip("rocketpy")
    import warnings

    warnings.filterwarnings("ignore", message=".*static margin.*")
    launch = tipoff.simulate(tipoff.Params(thrust_curve=REPO / "motors" / "progressive.eng"))
    rp = launch.takeoff_state["rocketpy"]
    env = rocketpy.Environment(latitude=0.0, longitude=0.0, elevation=rp["elevation_m"])
    motor = rocketpy.GenericMotor(
        thrust_source=[(0.0, 42000.0), (2.0, 78000.0)], burn_time=2.0, chamber_radius=0.18,
        chamber_height=1.8, chamber_position=0.9, propellant_initial_mass=50.0,
        nozzle_radius=0.1, dry_mass=10.0, dry_inertia=(10.0, 10.0, 1.0),
        center_of_dry_mass_position=0.9, nozzle_position=0.0,
    )
    j = 1600.0 * 16.0 / 12.0
    rocket = rocketpy.Rocket(radius=0.2, mass=1540.0, inertia=(j, j, 30.0), power_off_drag=0.5,
                             power_on_drag=0.5, center_of_mass_without_motor=0.0,
                             coordinate_system_orientation="tail_to_nose")
    rocket.add_motor(motor, position=-2.0)
    init = launch.rocketpy_initial_solution()
    flight = rocketpy.Flight(
        rocket, env, rail_length=8.0, inclination=rp["inclination_deg"], heading=rp["heading_deg"],
        initial_solution=init, max_time=init[0] + 0.2, max_time_step=1e-3, terminate_on_apogee=False,
    )
    assert list(flight.solution[0]) == init
