"""The hand-off into RocketPy: tipoff computes the rail (the tip-off), RocketPy flies on from
the take-off state. `launch.rocketpy_initial_solution()` goes straight into
`rocketpy.Flight(initial_solution=...)`.

    python examples/python/rocketpy_flight.py [OUT_DIR]  # writes OUT_DIR/rocketpy_flight.png

The vehicle is Table 1's (1600 kg, 4 m) with the motor motors/progressive.eng; its RocketPy
model (radius, drag, motor geometry) is illustrative, as in scripts/rocketpy_handoff.py (which
checks the hand-off). It has no fins: RocketPy's rocket is statically unstable, tumbles off the
rail's take-off pitch rate and falls back within 4 s -- the figure shows the hand-off working,
not a design. Needs tipoff, rocketpy 1.x (1.13 tried), matplotlib; run from the repository root.
"""

import math
import sys
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from rocketpy import Environment, Flight, GenericMotor, Rocket

import tipoff

out = Path(sys.argv[1] if len(sys.argv) > 1 else "results/python")
out.mkdir(parents=True, exist_ok=True)
warnings.filterwarnings("ignore", message=".*static margin.*")

motor_file = Path("motors/progressive.eng")
launch = tipoff.simulate(tipoff.Params(thrust_curve=motor_file, heading=math.radians(30.0)))
rp = launch.takeoff_state["rocketpy"]
print(f"take-off at t = {launch.takeoff.t_r:.4f} s, pitch rate {launch.takeoff.theta_dot_deg:.3f} deg/s")

# The motor as RocketPy reads it: the .eng points and its header's masses.
lines = [l.split() for l in motor_file.read_text().splitlines() if l.strip() and not l.startswith(";")]
header, pts = lines[0], [(float(t), float(f)) for t, f in lines[1:]]
prop, total = float(header[4]), float(header[5])
m_v, l_v = 1600.0, 4.0
j = m_v * l_v**2 / 12.0
env = Environment(latitude=0.0, longitude=0.0, elevation=rp["elevation_m"])
motor = GenericMotor(
    thrust_source=pts, burn_time=pts[-1][0], chamber_radius=0.18, chamber_height=1.8,
    chamber_position=0.9, propellant_initial_mass=prop, nozzle_radius=0.1,
    dry_mass=total - prop, dry_inertia=(10.0, 10.0, 1.0), center_of_dry_mass_position=0.9,
    nozzle_position=0.0,
)
rocket = Rocket(radius=0.2, mass=m_v - total, inertia=(j, j, 30.0), power_off_drag=0.5,
                power_on_drag=0.5, center_of_mass_without_motor=0.0,
                coordinate_system_orientation="tail_to_nose")
rocket.add_motor(motor, position=-2.0)

flight = Flight(
    rocket, env, rail_length=8.0, inclination=rp["inclination_deg"], heading=rp["heading_deg"],
    initial_solution=launch.rocketpy_initial_solution(), max_time=launch.takeoff.t_r + 5.0,
    terminate_on_apogee=False,
)
t = [s[0] for s in flight.solution]
z = [s[3] for s in flight.solution]
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(t, z)
ax.set_xlabel("t [s]")
ax.set_ylabel("altitude [m]")
ax.set_title("RocketPy from tipoff's take-off state")
fig.tight_layout()
fig.savefig(out / "rocketpy_flight.png", dpi=120)
print(f"wrote {out / 'rocketpy_flight.png'}")
