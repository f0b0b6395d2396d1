#!/usr/bin/env python3
"""Hand tipoff's take-off state to RocketPy and check that RocketPy starts from it.

Run from the repository root:

    python3 scripts/rocketpy_handoff.py            # makes target/rocketpy-venv, pip install rocketpy
    python3 scripts/rocketpy_handoff.py --no-venv  # a Python that already has RocketPy 1.x

It builds (or uses, --sweep) the `sweep` binary, launches Table 1's launcher on the synthetic
progressive grain (motors/progressive.eng) with the guideway heading 60 deg, reads the
`takeoff.json` that `sweep launch` writes, builds a simple documented rocket in RocketPy and
starts a `Flight` from our `rocketpy.initial_solution`. Checks (exit 1 if one fails):

1. RocketPy's first state is ours, number for number;
2. its attitude angle at t0 is the rail inclination plus the take-off pitch theta_r
   (1e-9 deg), and the rocket's axis points along the rail's heading (1e-9 deg);
3. the attitude changes at our pitch rate just after t0 (1 %: the rocket below has no fins
   and a thrust along its axis, so nothing but gravity's negligible gyroscopic coupling
   changes the rate over 10 ms);
4. with zero tip-off our quaternion (`rail_quaternion`: theta_r = 0, rate 0) equals the one
   RocketPy builds for its own rail at that inclination and heading (1e-12);
5. a second launch in a 4 m/s crosswind from the left (the vehicle with aerodynamics,
   docs/MODEL.md "Wind at the rail"): RocketPy's first state is ours; the rocket's axis at t0
   is the rail's axis pitched by theta_r and yawed right by psi_r (1e-9 in each component of
   the unit vector); and the axis turns sideways at our yaw rate just after t0 (its component
   along the rail's horizontal normal changes at psi_r' to 2 %: over 10 ms the rate itself
   changes by a few per cent in RocketPy's moment-free flight through the pitch rate's
   coupling, cos(psi) and gravity's turning of the path).

The rocket: Table 1's vehicle (1600 kg at ignition, 4 m, pitch inertia m L^2 / 12 =
2133.3 kg m^2 about the CG) as a 0.4 m diameter body of 1522 kg (without motor) plus a
`GenericMotor` with our curve (propellant 50.16 kg, dry 27.84 kg, from the .eng header),
constant drag coefficient 0.5, no aerodynamic surfaces. The masses and inertias are
approximately Table 1's: RocketPy adds the motor's with the parallel-axis theorem.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MOTOR = ROOT / "motors" / "progressive.eng"
HEADING_DEG = 60.0


def ensure_rocketpy(args):
    """Re-run this script in a venv with RocketPy unless --no-venv or already there."""
    if args.no_venv or os.environ.get("TIPOFF_HANDOFF_VENV"):
        return
    venv = Path(args.venv)
    py = venv / "bin" / "python"
    if not py.exists():
        print(f"creating {venv} and installing rocketpy ...", flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    has = subprocess.run([str(py), "-c", "import rocketpy"], capture_output=True).returncode == 0
    if not has:
        subprocess.run([str(py), "-m", "pip", "install", "-q", "rocketpy>=1,<2"], check=True)
    env = dict(os.environ, TIPOFF_HANDOFF_VENV="1")
    sys.exit(subprocess.run([str(py), __file__, *sys.argv[1:]], env=env).returncode)


def sweep_binary(args):
    if args.sweep:
        return Path(args.sweep)
    subprocess.run(["cargo", "build", "--release", "--locked", "--bin", "sweep"], cwd=ROOT, check=True)
    return ROOT / "target" / "release" / "sweep"


def crosswind_launch(sweep):
    """`sweep launch` of the same launcher with aerodynamics (S = 0.3 m^2, C_N_alpha = 8, the
    centre of pressure 1 m from the tail) in a 4 m/s wind from the left of the heading: its
    take-off document."""
    with tempfile.TemporaryDirectory() as tmp:
        launch = Path(tmp) / "crosswind.toml"
        launch.write_text(
            f'thrust_curve = "{MOTOR}"\nheading = {math.radians(HEADING_DEG)!r}\n'
            f'wind_speed = 4.0\nwind_from_deg = {HEADING_DEG - 90.0 + 360.0!r}\n'
            'aero = { ref_area = 0.3, c_n_alpha = 8.0, cp_from_nose = 3.0 }\n'
        )
        out = Path(tmp) / "out" / "history.csv"
        subprocess.run([str(sweep), "launch", str(launch), "--out", str(out), "--quiet"], check=True)
        return json.loads((out.parent / "takeoff.json").read_text())


def read_eng(path):
    """The .eng header fields and the (t, P) points, (0, 0) first, as sweep reads them."""
    header, pts = None, []
    for line in path.read_text().splitlines():
        body = line.split(";")[0].strip()
        if not body:
            continue
        if header is None:
            header = body.split()
            continue
        t, f = map(float, body.split())
        pts.append([t, f])
    if pts[0][0] > 0:
        pts.insert(0, [0.0, 0.0])
    return header, pts


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--venv", default=str(ROOT / "target" / "rocketpy-venv"))
    ap.add_argument("--no-venv", action="store_true", help="use this Python (it has RocketPy)")
    ap.add_argument("--sweep", help="the sweep binary (default: cargo build --release)")
    args = ap.parse_args()
    ensure_rocketpy(args)

    import warnings
    from importlib.metadata import version

    import numpy as np
    from rocketpy import Environment, Flight, GenericMotor, Rocket

    # No fins: RocketPy warns of a negative static margin; aerodynamics do not enter the checks.
    warnings.filterwarnings("ignore", message=".*static margin.*")

    sweep = sweep_binary(args)
    with tempfile.TemporaryDirectory() as tmp:
        launch = Path(tmp) / "handoff.toml"
        launch.write_text(
            f'thrust_curve = "{MOTOR}"\nheading = {math.radians(HEADING_DEG)!r}\n'
        )
        out = Path(tmp) / "out" / "history.csv"
        subprocess.run([str(sweep), "launch", str(launch), "--out", str(out), "--quiet"], check=True)
        take = json.loads((out.parent / "takeoff.json").read_text())

    rp = take["rocketpy"]
    sol = rp["initial_solution"]
    t0 = sol[0]
    header, pts = read_eng(MOTOR)
    prop, total = float(header[4]), float(header[5])
    burn = pts[-1][0]
    m_v, l_v = 1600.0, 4.0
    j = m_v * l_v**2 / 12.0

    env = Environment(latitude=0.0, longitude=0.0, elevation=rp["elevation_m"])
    motor = GenericMotor(
        thrust_source=pts,
        burn_time=burn,
        chamber_radius=0.18,
        chamber_height=1.8,
        chamber_position=0.9,
        propellant_initial_mass=prop,
        nozzle_radius=0.1,
        dry_mass=total - prop,
        dry_inertia=(10.0, 10.0, 1.0),
        center_of_dry_mass_position=0.9,
        nozzle_position=0.0,
    )
    rocket = Rocket(
        radius=0.2,
        mass=m_v - total,
        inertia=(j, j, 30.0),
        power_off_drag=0.5,
        power_on_drag=0.5,
        center_of_mass_without_motor=0.0,
        coordinate_system_orientation="tail_to_nose",
    )
    rocket.add_motor(motor, position=-2.0)

    common = dict(rail_length=8.0, inclination=rp["inclination_deg"], heading=rp["heading_deg"])
    flight = Flight(
        rocket, env, initial_solution=sol, max_time=t0 + 1.0, max_time_step=1e-3,
        terminate_on_apogee=False, **common,
    )
    rail = Flight(rocket, env, max_time=0.05, terminate_on_apogee=False, **common)

    checks = []

    def check(name, ok, detail):
        checks.append(ok)
        print(f"[{'ok' if ok else 'FAIL'}] {name}: {detail}")

    first = list(flight.solution[0])
    check("first state is ours", first == sol, f"t0 = {t0:.6f} s, max |diff| = "
          f"{max(abs(a - b) for a, b in zip(first, sol)):.3e}")
    att = flight.attitude_angle(t0)
    want = rp["attitude_inclination_deg"]
    check("attitude at t0 = inclination + theta_r", abs(att - want) < 1e-9,
          f"{att:.9f} deg vs {rp['inclination_deg']:.6f} + {take['attitude']['theta_r_deg']:.6f} = {want:.9f} deg")
    az = math.degrees(math.atan2(flight.attitude_vector_x(t0), flight.attitude_vector_y(t0))) % 360
    check("rocket axis along the heading", abs(az - HEADING_DEG) < 1e-9, f"azimuth {az:.9f} deg")
    dt = 0.01
    rate = (flight.attitude_angle(t0 + dt) - att) / dt
    want_rate = math.degrees(take["pitch_rate"]["theta_r_dot_rad_s"])
    check("pitch rate carried (w1)", abs(rate - want_rate) < 0.01 * abs(want_rate),
          f"attitude rate over 10 ms {rate:.4f} deg/s vs theta_r' {want_rate:.4f} deg/s")
    q_rail = list(rail.initial_solution[7:11])
    diff = max(abs(a - b) for a, b in zip(q_rail, rp["rail_quaternion"]))
    check("zero tip-off: our quaternion is RocketPy's rail quaternion", diff < 1e-12,
          f"RocketPy {np.round(q_rail, 12).tolist()} vs ours {np.round(rp['rail_quaternion'], 12).tolist()}")
    # 5. The crosswind: the yaw carried.
    windy = crosswind_launch(sweep)
    wrp = windy["rocketpy"]
    wsol = wrp["initial_solution"]
    wt0 = wsol[0]
    wflight = Flight(
        rocket, env, initial_solution=wsol, max_time=wt0 + 0.2, max_time_step=1e-3,
        terminate_on_apogee=False, **common,
    )
    wfirst = list(wflight.solution[0])
    check("crosswind: first state is ours", wfirst == wsol,
          f"psi_r = {windy['yaw']['psi_r_deg']:.6f} deg, max |diff| = "
          f"{max(abs(a - b) for a, b in zip(wfirst, wsol)):.3e}")
    axes = windy["frames"]["axes_in_enu"]
    th, ps = windy["attitude"]["theta_r_rad"], windy["yaw"]["psi_r_rad"]
    want_axis = [math.cos(ps) * (math.cos(th) * axes["x"][i] + math.sin(th) * axes["y"][i])
                 + math.sin(ps) * axes["z"][i] for i in range(3)]
    def axis(t):
        return [wflight.attitude_vector_x(t), wflight.attitude_vector_y(t), wflight.attitude_vector_z(t)]
    got_axis = axis(wt0)
    err = max(abs(a - b) for a, b in zip(got_axis, want_axis))
    check("crosswind: the axis pitched by theta_r and yawed by psi_r", err < 1e-9,
          f"max component error {err:.3e}")
    side = lambda t: sum(a * z for a, z in zip(axis(t), axes["z"]))
    side_rate = (side(wt0 + dt) - side(wt0)) / dt
    want_side = windy["yaw"]["psi_r_dot_rad_s"] * math.cos(ps)
    check("crosswind: yaw rate carried (w2)", abs(side_rate - want_side) < 0.02 * abs(want_side),
          f"sideways turn of the axis over 10 ms {side_rate:.6f} rad/s vs psi_r' cos(psi_r) {want_side:.6f} rad/s")
    print(f"RocketPy {version('rocketpy')}; take-off speed {take['cg']['speed_m_s']:.3f} m/s; "
          f"after 1 s of flight: altitude {flight.z(t0 + 1.0):.2f} m, speed {flight.speed(t0 + 1.0):.2f} m/s")
    sys.exit(0 if all(checks) else 1)


if __name__ == "__main__":
    main()
