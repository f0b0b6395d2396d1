"""Params: Table 1 defaults, keywords, replace, dicts, the paper's cases, pickling, and bad
input rejected with the parameter file's message."""

from __future__ import annotations

import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import tipoff
from conftest import REPO, sweep


def test_defaults_are_table_1():
    # Table 1 of Chou, Cheng & Huang (2013), as crates/tipoff/src/params.rs documents each field.
    p = tipoff.Params()
    assert (p.e_v_i_v, p.rho_v_a_v, p.xi_v, p.l_v) == (1.2e7, 400.0, 0.03, 4.0)
    assert (p.e_g_i_g, p.rho_g_a_g, p.xi_g, p.l_g) == (1.2e7, 150.0, 0.03, 8.0)
    assert (p.theta_e, p.d, p.r1_d, p.zeta_r, p.t_b, p.p_max) == (0.5, 3.7, 2.5, 0.1, 0.1, 7.0e4)
    assert (p.n_v, p.n_g, p.g) == (10, 10, 9.81)
    # Unstated in the paper (docs/MODEL.md): symmetric overhang, uniform-beam inertia.
    assert p.d_r is None and p.j is None and p.zeta_f is None
    assert p.derived["d_r"] == pytest.approx(0.15, rel=1e-15)
    assert p.derived["j"] == pytest.approx(1600.0 * 16.0 / 12.0, rel=1e-15)
    assert p == tipoff.Params.case3()


def test_every_parameter_is_an_attribute_and_a_key():
    p = tipoff.Params()
    d = p.to_dict()
    for k, v in d.items():
        assert getattr(p, k) == v
    assert d["solver"]["rtol"] == 1e-6 and d["regime"]["max_slope"] == 0.15
    # The optional parameters are there at their defaults.
    for k in ("thrust_curve", "thrust_scale", "rail_stop", "heading", "thrust_offset", "shoes", "restitution"):
        assert k in d
    with pytest.raises(AttributeError, match="no parameter `lg`"):
        p.lg


def test_keywords_nested_and_dotted():
    a = tipoff.Params(l_g=10.0, d=3.0, solver={"rtol": 1e-8})
    b = tipoff.Params(**{"l_g": 10, "d": 3.0, "solver.rtol": 1e-8})
    assert a == b
    assert (a.l_g, a.d, a.solver["rtol"]) == (10.0, 3.0, 1e-8)
    assert a.solver["atol"] == 1e-8  # untouched
    assert tipoff.Params(l_g=np.float64(10.0), n_v=np.int64(4)).n_v == 4


def test_presets_apply_first():
    rr = tipoff.Params(model="rigid_rigid", rigid="true", l_g=9.0)
    assert rr.rigid_vehicle and rr.rigid_guideway and rr.l_g == 9.0
    assert tipoff.Params(model="yao_zhang").pivot == "full"


def test_replace_and_immutability():
    p = tipoff.Params(l_g=10.0)
    q = p.replace(d=3.0)
    assert (q.l_g, q.d, p.d) == (10.0, 3.0, 3.7)
    # A preset applies to these parameters: l_g stays.
    r = p.replace(model="rigid_rigid", rigid="true")
    assert r.rigid_vehicle and r.l_g == 10.0
    with pytest.raises(AttributeError, match="immutable"):
        p.l_g = 3.0


@pytest.mark.parametrize(
    "p",
    [
        tipoff.Params.case1(),
        tipoff.Params.case2(),
        tipoff.Params.case3(),
        tipoff.Params(shoes={"rear": "resting"}, restitution=0.3, heading=1.0, thrust_offset=0.01),
        tipoff.Params(thrust_curve=[(0.0, 0.0), (0.1, 7.0e4), (2.0, 7.0e4)], rail_stop=True),
    ],
    ids=["case1", "case2", "case3", "resting", "curve"],
)
def test_dict_and_pickle_round_trips(p):
    assert tipoff.Params.from_dict(p.to_dict()) == p
    assert tipoff.Params(**p.to_dict()).to_dict() == p.to_dict()
    q = pickle.loads(pickle.dumps(p))
    assert q == p and q.to_dict() == p.to_dict()


def test_cases_are_the_papers_models():
    c1, c2 = tipoff.Params.case1(), tipoff.Params.case2()
    # Cases 1-2: pseudo-rigid EI = 1.2e15 (the paper's Sec. 3), for the vehicle and for both.
    assert c1.e_v_i_v == c1.e_g_i_g == 1.2e15
    assert c2.e_v_i_v == 1.2e15 and c2.e_g_i_g == 1.2e7
    assert tipoff.Params.case1() != tipoff.Params.case3()


def _theta_dot(p):
    return tipoff.takeoff(p).theta_dot_deg


def test_params_cross_processes():
    # What multiprocessing and joblib do: pickle to a worker, launch there.
    ps = [tipoff.Params.case3(), tipoff.Params(l_g=10.0)]
    with ProcessPoolExecutor(max_workers=1) as ex:
        remote = list(ex.map(_theta_dot, ps))
    assert remote == [_theta_dot(p) for p in ps]


def test_thrust_curve_from_arrays_and_from_a_motor_file(tmp_path):
    t = np.array([0.0, 0.1, 2.0])
    f = np.array([0.0, 7.0e4, 7.0e4])
    a = tipoff.Params(thrust_curve=(t, f))
    b = tipoff.Params(thrust_curve=list(zip(t, f)))
    assert a == b and a.thrust_curve == {"points": [[0.0, 0.0], [0.1, 7.0e4], [2.0, 7.0e4]]}
    # The synthetic motors are sized for Table 1's 1 600 kg vehicle; the published one for a
    # sounding rocket of ~80 kg (studies/sounding_rocket.toml), too weak for Table 1's vehicle:
    # refused, naming the peak and the weight it must exceed.
    m = tipoff.Params(thrust_curve=REPO / "motors" / "progressive.eng")
    assert len(m.thrust_curve["points"]) >= 2
    published = REPO / "motors" / "Cesaroni_8634M6400-P.eng"
    rocket = tipoff.Params(
        l_v=3.0, m_v=80.0, theta_e_deg=85.0, d=2.0, d_r=0.2, r1_d=1.0, thrust_curve=published
    )
    assert len(rocket.thrust_curve["points"]) == 13  # its 12 points and (0, 0) inserted
    with pytest.raises(ValueError, match="peak must exceed the weight component"):
        tipoff.Params(thrust_curve=published)
    with pytest.raises(ValueError, match="`thrust_curve`"):
        tipoff.Params(thrust_curve=str(tmp_path / "missing.eng"))


def test_the_ramp_beside_a_curve_is_refused_as_a_parameter_file_refuses_it(tmp_path):
    # The curve replaces the ramp: p_max and t_b beside it used to be taken and ignored (the
    # launch the curve's alone), where `sweep launch` refuses them.
    pts = [(0.0, 0.0), (0.1, 1.0e5), (1.0, 1.0e5), (1.1, 0.0)]
    for ramp in ("p_max", "t_b"):
        with pytest.raises(ValueError) as e:
            tipoff.Params(thrust_curve=pts, **{ramp: 0.3 if ramp == "t_b" else 8.0e4})
        assert str(e.value).startswith(f"`{ramp}`: `{ramp}` describes the paper's thrust ramp")
        with pytest.raises(ValueError, match=f"`{ramp}`"):
            tipoff.Params(thrust_curve=pts).replace(**{ramp: 0.3 if ramp == "t_b" else 8.0e4})
    (tmp_path / "c.csv").write_text("time_s,thrust_n\n0,0\n0.1,100000\n1,100000\n1.1,0\n")
    msg = _cli_message(tmp_path, 'thrust_curve = "c.csv"\np_max = 80000.0\n')
    assert "`p_max`: `p_max` describes the paper's thrust ramp" in msg, msg
    # The round trip (to_dict gives p_max and t_b beside the curve) and the ramp's keys
    # where no curve is: unchanged.
    c = tipoff.Params(thrust_curve=pts)
    assert tipoff.Params.from_dict(c.to_dict()) == c
    assert tipoff.Params(thrust_curve=pts, p_max=None).p_max == 7.0e4
    assert tipoff.Params(p_max=8.0e4).replace(thrust_curve=pts).p_max == 8.0e4


def test_an_inline_curve_breaking_a_rule_is_not_called_a_default():
    with pytest.raises(ValueError) as e:
        tipoff.Params(thrust_curve=[(0.0, 1.0e5)])
    assert "at least 2 points (it has 1)" in str(e.value) and "not set" not in str(e.value)


def _cli_message(tmp_path, text):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    out = sweep("launch", str(f), "--out", str(tmp_path / "h"), check=False)
    assert out.returncode == 2, out.stderr
    return out.stderr


@pytest.mark.parametrize(
    "kwargs, toml",
    [
        ({"l_g": -1.0}, "l_g = -1.0"),
        ({"xi_v": 1.5}, "xi_v = 1.5"),
        ({"lg": 8.0}, "lg = 8.0"),
        ({"n_v": 2.5}, "n_v = 2.5"),
        ({"shoes": "hooked"}, 'shoes = "hooked"'),
        ({"model": "elastic"}, 'model = "elastic"'),
        ({"p_max": 1000.0}, "p_max = 1000.0"),
        ({"solver.rtol": -1.0}, "solver.rtol = -1.0"),
    ],
)
def test_bad_values_raise_the_parameter_files_message(tmp_path, kwargs, toml):
    with pytest.raises(ValueError) as e:
        tipoff.Params(**kwargs)
    msg = str(e.value)
    key = next(iter(kwargs)).split(".")[0]
    assert msg.startswith("`"), msg
    assert key in msg
    # `sweep launch` prints `<file>: <the same message>`.
    assert f"{tmp_path / 'bad.toml'}: {msg}" in _cli_message(tmp_path, toml + "\n")


def test_bad_types_and_names():
    with pytest.raises(ValueError, match="did you mean `l_g`"):
        tipoff.Params(l_gg=1.0)
    with pytest.raises(ValueError, match="`l_g`"):
        tipoff.Params(l_g="long")
    with pytest.raises(ValueError, match="`l_g`: expected a number"):
        tipoff.Params(l_g=object())
    with pytest.raises(ValueError, match="case 4"):
        tipoff.Params._wrap(tipoff._native.case(4))


def test_a_designers_inputs_equal_the_fields_bit_for_bit():
    # m_v (kg) for rho_v_a_v = m_v / l_v, degrees for the radian keys (docs/PARAMETERS.md):
    # the engine converts with m_v / l_v and Rust's f64::to_radians, x * (pi / 180), which is
    # math.radians's formula too, so the parameters are equal field by field.
    import math

    p = tipoff.Params(m_v=80, l_v=4.5, theta_e_deg=85, heading_deg=90)
    q = tipoff.Params(rho_v_a_v=80 / 4.5, l_v=4.5, theta_e=math.radians(85), heading=math.radians(90))
    assert p == q
    assert p.rho_v_a_v == 80 / 4.5 and p.derived["m_v"] == 80.0
    assert p.theta_e == math.radians(85)
    # The regime's angle limits in degrees, dotted or nested; inf switches a check off.
    r = tipoff.Params(regime={"max_abs_theta_deg": 10, "max_slope_deg": float("inf")})
    # (the dict writes an infinite limit as the JSON form does, "inf")
    assert r.regime["max_abs_theta"] == math.radians(10) and r.regime["max_slope"] == "inf"
    assert tipoff.Params(**{"regime.max_abs_theta_deg": 10}) == r.replace(regime={"max_slope": 0.15})
    # replace: m_v with the copy's own l_v.
    assert p.replace(m_v=120).rho_v_a_v == 120 / 4.5
    assert "m_v" not in p.to_dict()  # the dict holds the fields: rho_v_a_v, theta_e


def test_a_designers_inputs_refused_with_their_field():
    with pytest.raises(ValueError, match="`m_v` and `rho_v_a_v` are the same parameter .*not both"):
        tipoff.Params(m_v=80, rho_v_a_v=20)
    with pytest.raises(ValueError, match="`theta_e_deg` and `theta_e`"):
        tipoff.Params(theta_e=0.5, theta_e_deg=30)
    with pytest.raises(ValueError, match="expected a number"):
        tipoff.Params(theta_e_deg="85 deg")
    with pytest.raises(ValueError, match="`m_g` is derived"):
        tipoff.Params(m_g=900)
