//! The take-off state of a launch, handed on (`takeoff.json`, written by `sweep launch`
//! beside the history): time, CG position and velocity in the guideway frame and in an
//! east-north-up frame, attitude and pitch rate, and RocketPy's `initial_solution`.
//!
//! **Guideway frame** (origin at the guideway's lower support, the `zeta = 0` end): `x` along
//! the undeflected guideway, upward; `y` normal to it in the vertical plane, away from the
//! ground (the model's transverse direction: gravity is `-m g cos(theta_E)` along it); `z =
//! x × y`, horizontal, to the right looking up the guideway. The model has no shoe heights:
//! the vehicle's axis lies on the guideway line at rest, so the CG is at `x = zeta + r_1 d
//! cos(theta_r)`, `y = w_cg` (Eq. 2.25), with velocity `zeta' - r_1 d sin(theta_r) theta_r'`,
//! `w_cg'` (Eq. 2.26), `z = 0`.
//!
//! **ENU** (east, north, up; origin at the lower support, on the ground): the guideway climbs
//! at `theta_E` towards the azimuth `heading` (clockwise from north): `x = (sin h cos
//! theta_E, cos h cos theta_E, sin theta_E)`, `y = (-sin h sin theta_E, -cos h sin theta_E,
//! cos theta_E)`, `z = (cos h, -sin h, 0)`.
//!
//! **RocketPy** (`rocketpy.Flight`, read in its 1.x source, `Flight.__init_flight_state` and
//! `tools.euler313_to_quaternions`): the state `[t, x, y, z, vx, vy, vz, e0, e1, e2, e3, w1,
//! w2, w3]` has the centre of mass in the inertial ENU frame (`z` the altitude above sea
//! level: RocketPy starts its own rail at `z = env.elevation`; ours is for elevation 0, add
//! the launch site's), the inertial velocity, the Euler parameters of the body frame (body `z`
//! the rocket's axis, tail to nose) and the body-frame angular velocity. RocketPy builds its
//! rail attitude as `euler313_to_quaternions(phi = 0, theta = inclination - 90 deg, psi =
//! -heading)` (spin, nutation, precession; the spin offset of rail buttons aside); tip-off
//! pitches the rocket in the vertical plane of the rail, so our attitude is the same call with
//! the inclination `theta_E + theta_r` (rigid-body pitch, nose-up positive; the elastic
//! vibration about it is not a rigid-body state). With spin 0 the body `x` axis is the
//! nutation axis (horizontal, to the right of the rail: our `z`), and a nose-up pitch rate is
//! `+w1`: `[w1, w2, w3] = [theta_r', 0, 0]`. `t` is our `t_R`: RocketPy's motor burns from
//! `t = 0`, as ours.

use serde_json::{json, Value as Json};
use tipoff::{Params, Sample, Summary};

/// `euler313_to_quaternions(phi, theta, psi)` exactly as RocketPy's `tools.py` writes it:
/// spin `phi`, nutation `theta`, precession `psi`, rad; returns `[e0, e1, e2, e3]`.
pub fn euler313_to_quaternions(phi: f64, theta: f64, psi: f64) -> [f64; 4] {
    let (sphi, cphi) = (phi / 2.0).sin_cos();
    let (stheta, ctheta) = (theta / 2.0).sin_cos();
    let (spsi, cpsi) = (psi / 2.0).sin_cos();
    [
        cphi * ctheta * cpsi - sphi * ctheta * spsi,
        cphi * cpsi * stheta + sphi * stheta * spsi,
        cphi * stheta * spsi - sphi * cpsi * stheta,
        cphi * ctheta * spsi + ctheta * cpsi * sphi,
    ]
}

/// The guideway frame's axes `x`, `y`, `z` in ENU (module docs).
pub fn guideway_axes(theta_e: f64, heading: f64) -> [[f64; 3]; 3] {
    let (se, ce) = theta_e.sin_cos();
    let (sh, ch) = heading.sin_cos();
    [
        [sh * ce, ch * ce, se],
        [-sh * se, -ch * se, ce],
        [ch, -sh, 0.0],
    ]
}

/// `a x + b y` (guideway components `[a, b]`, `z` = 0) in ENU.
fn enu(axes: &[[f64; 3]; 3], a: f64, b: f64) -> [f64; 3] {
    [0, 1, 2].map(|i| a * axes[0][i] + b * axes[1][i])
}

/// RocketPy's attitude quaternion for a rail at `theta_e` (rad) and `heading` (rad, from
/// north) with the rocket pitched nose-up by `pitch` (rad) in the rail's vertical plane.
pub fn rocketpy_quaternion(theta_e: f64, heading: f64, pitch: f64) -> [f64; 4] {
    euler313_to_quaternions(0.0, theta_e + pitch - std::f64::consts::FRAC_PI_2, -heading)
}

/// RocketPy's attitude quaternion as [`rocketpy_quaternion`], then yawed by `yaw` (rad, the
/// axis turned to the right of the rail, about the body `y` axis, which points towards the
/// guideway): `e_rail(pitch) * (cos(yaw/2), 0, sin(yaw/2), 0)`.
pub fn rocketpy_attitude(theta_e: f64, heading: f64, pitch: f64, yaw: f64) -> [f64; 4] {
    let [w, x, y, z] = rocketpy_quaternion(theta_e, heading, pitch);
    let (s, c) = (yaw / 2.0).sin_cos();
    // (w, x, y, z) * (c, 0, s, 0).
    [w * c - y * s, x * c - z * s, y * c + w * s, z * c + x * s]
}

/// RocketPy's `initial_solution` for the take-off of a launch with parameters `p` and summary
/// `s`: the pitch plane's sample at `t_R`, and the yaw plane's when a crosswind moved it
/// ([`tipoff::WindSummary::yaw_at_t_r`]).
pub fn initial_solution(p: &Params, s: &Summary) -> [f64; 14] {
    let yaw = s.wind.and_then(|w| w.yaw_at_t_r);
    match yaw {
        None => pitch_initial_solution(p, &s.at_t_r),
        Some(y) => yawed_initial_solution(p, &s.at_t_r, &y),
    }
}

/// The state of a take-off in both planes: the CG at `x = zeta + r_1 d cos(theta_r)
/// cos(psi_r)`, `y = w_cg`, `z` = the yaw plane's `w_cg`; the attitude [`rocketpy_attitude`];
/// the body rates of `e_rail R_x(theta_r) R_y(psi_r)`, `[theta_r' cos(psi_r), psi_r',
/// theta_r' sin(psi_r)]`.
fn yawed_initial_solution(p: &Params, s: &Sample, y: &Sample) -> [f64; 14] {
    let axes = guideway_axes(p.theta_e, p.heading);
    let (st, ct) = s.theta_r.sin_cos();
    let (sp, cp) = y.theta_r.sin_cos();
    let (td, pd) = (s.theta_r_dot, y.theta_r_dot);
    let x = s.zeta + p.r1_d * ct * cp;
    let vx = s.zeta_dot - p.r1_d * (st * cp * td + ct * sp * pd);
    let pos = enu3(&axes, [x, s.w_cg, y.w_cg]);
    let vel = enu3(&axes, [vx, s.w_cg_dot, y.w_cg_dot]);
    let e = rocketpy_attitude(p.theta_e, p.heading, s.theta_r, y.theta_r);
    state(s.t, pos, vel, e, [td * cp, pd, td * sp])
}

/// RocketPy's state vector `[t, x, y, z, vx, vy, vz, e0, e1, e2, e3, w1, w2, w3]`.
fn state(t: f64, pos: [f64; 3], vel: [f64; 3], e: [f64; 4], w: [f64; 3]) -> [f64; 14] {
    let mut out = [0.0; 14];
    out[0] = t;
    out[1..4].copy_from_slice(&pos);
    out[4..7].copy_from_slice(&vel);
    out[7..11].copy_from_slice(&e);
    out[11..].copy_from_slice(&w);
    out
}

/// `a x + b y + c z` (guideway components) in ENU.
fn enu3(axes: &[[f64; 3]; 3], [a, b, c]: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| a * axes[0][i] + b * axes[1][i] + c * axes[2][i])
}

/// RocketPy's `initial_solution` for the pitch plane's take-off sample `s` alone (no yaw).
fn pitch_initial_solution(p: &Params, s: &Sample) -> [f64; 14] {
    let axes = guideway_axes(p.theta_e, p.heading);
    let (sn, cs) = s.theta_r.sin_cos();
    let pos = enu(&axes, s.zeta + p.r1_d * cs, s.w_cg);
    let vel = enu(&axes, s.zeta_dot - p.r1_d * sn * s.theta_r_dot, s.w_cg_dot);
    let e = rocketpy_quaternion(p.theta_e, p.heading, s.theta_r);
    state(s.t, pos, vel, e, [s.theta_r_dot, 0.0, 0.0])
}

/// The document `takeoff.json` holds for the take-off of a launch with parameters `p` and
/// summary `summary` (at `t_R`): the pitch plane's state ([`pitch_document`]), and with
/// aerodynamics the wind, the angles of attack and the yaw plane's state, the CG and the
/// RocketPy state then in both planes.
pub fn document(p: &Params, summary: &Summary) -> Json {
    let mut doc = pitch_document(p, &summary.at_t_r);
    let Some(w) = summary.wind else {
        return doc;
    };
    let sol = initial_solution(p, summary);
    let wind = p.wind();
    doc["wind"] = json!({
        "speed_m_s": p.wind_speed,
        "from_deg": p.wind_from.to_degrees(),
        "components_m_s": {"along_rail": wind.along, "pitch_plane": wind.pitch, "yaw_plane": wind.yaw},
        "airspeed_m_s": w.airspeed,
        "aoa_deg": w.aoa().to_degrees(),
        "aoa_pitch_deg": w.aoa_pitch().to_degrees(),
        "aoa_yaw_deg": w.aoa_yaw().to_degrees(),
        "normal_force_n": {"pitch_plane": w.normal_force_pitch, "yaw_plane": w.normal_force_yaw},
    });
    if let Some(y) = w.yaw_at_t_r {
        doc["yaw"] = json!({
            "psi_r_rad": y.theta_r,
            "psi_r_deg": y.theta_r.to_degrees(),
            "psi_rad": y.theta,
            "psi_deg": y.theta.to_degrees(),
            "psi_r_dot_rad_s": y.theta_r_dot,
            "psi_dot_rad_s": y.theta_dot,
            "note": "the yaw plane (horizontal, to the right of the heading positive): psi_r the rigid-body yaw, psi Eq. 2.27 in that plane",
        });
        let g = &mut doc["cg"]["guideway"];
        g["position_m"][2] = json!(y.w_cg);
        g["velocity_m_s"][2] = json!(y.w_cg_dot);
        doc["cg"]["enu"] = json!({"position_m": &sol[1..4], "velocity_m_s": &sol[4..7]});
        doc["cg"]["speed_m_s"] = json!(sol[4..7].iter().map(|v| v * v).sum::<f64>().sqrt());
        doc["rocketpy"]["initial_solution"] = json!(sol);
        doc["rocketpy"]["conventions"] = json!("Flight(..., initial_solution=...): [t, x, y, z, vx, vy, vz, e0, e1, e2, e3, w1, w2, w3]; x, y, z: CG in ENU (z for a launch site at elevation 0: add env.elevation); e: euler313_to_quaternions(0, theta_e + theta_r - pi/2, -heading) * (cos(psi_r/2), 0, sin(psi_r/2), 0) (the rail attitude pitched by theta_r about body x, then yawed right by psi_r about body y); w: body rates [theta_r' cos(psi_r), psi_r', theta_r' sin(psi_r)]; rail_quaternion: the same with theta_r = psi_r = 0");
    }
    doc
}

/// The pitch plane's part of [`document`] for its take-off sample `s` (the whole document
/// without aerodynamics).
fn pitch_document(p: &Params, s: &Sample) -> Json {
    let axes = guideway_axes(p.theta_e, p.heading);
    let (sn, cs) = s.theta_r.sin_cos();
    let (gx, gy) = (s.zeta + p.r1_d * cs, s.w_cg);
    let (gvx, gvy) = (s.zeta_dot - p.r1_d * sn * s.theta_r_dot, s.w_cg_dot);
    let sol = pitch_initial_solution(p, s);
    json!({
        "format": "tipoff-takeoff/1",
        "units": "SI: m, m/s, rad, rad/s; *_deg in deg",
        "t_s": s.t,
        "frames": {
            "guideway": "origin at the guideway's lower support; x along the undeflected guideway (up), y normal to it in the vertical plane (away from the ground), z = x cross y (horizontal, right looking up the guideway)",
            "enu": "east, north, up; origin at the guideway's lower support (ground level); the guideway climbs at theta_e towards heading (clockwise from north)",
            "axes_in_enu": {"x": axes[0], "y": axes[1], "z": axes[2]},
        },
        "theta_e_rad": p.theta_e,
        "heading_rad": p.heading,
        "cg": {
            "guideway": {"position_m": [gx, gy, 0.0], "velocity_m_s": [gvx, gvy, 0.0]},
            "enu": {"position_m": &sol[1..4], "velocity_m_s": &sol[4..7]},
            "speed_m_s": (gvx * gvx + gvy * gvy).sqrt(),
        },
        "attitude": {
            "theta_r_rad": s.theta_r,
            "theta_r_deg": s.theta_r.to_degrees(),
            "theta_rad": s.theta,
            "theta_deg": s.theta.to_degrees(),
            "note": "theta_r: rigid-body pitch (nose-up positive), which the RocketPy state carries; theta: the vehicle formulation's pitch (Eq. 2.27, the paper's output)",
        },
        "pitch_rate": {
            "theta_r_dot_rad_s": s.theta_r_dot,
            "theta_dot_rad_s": s.theta_dot,
            "theta_dot_plain_rad_s": s.theta_dot_plain,
        },
        "rocketpy": {
            "initial_solution": sol,
            "inclination_deg": p.theta_e.to_degrees(),
            "heading_deg": p.heading.to_degrees(),
            "attitude_inclination_deg": (p.theta_e + s.theta_r).to_degrees(),
            "rail_quaternion": rocketpy_quaternion(p.theta_e, p.heading, 0.0),
            "elevation_m": 0.0,
            "conventions": "Flight(..., initial_solution=...): [t, x, y, z, vx, vy, vz, e0, e1, e2, e3, w1, w2, w3]; x, y, z: CG in ENU (z for a launch site at elevation 0: add env.elevation); e: euler313_to_quaternions(0, theta_e + theta_r - pi/2, -heading) as RocketPy builds its rail attitude; w: body rates, w1 = theta_r' (nose-up), w2 = w3 = 0; rail_quaternion: the same with theta_r = 0",
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64, what: &str) {
        assert!((a - b).abs() <= tol, "{what}: {a} vs {b}");
    }

    /// Rotate `v` by the quaternion `e` (body to inertial, `v_I = e v_B e*`).
    fn rotate(e: [f64; 4], v: [f64; 3]) -> [f64; 3] {
        let [w, x, y, z] = e;
        let r = [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ];
        [0, 1, 2].map(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
    }

    /// The quaternion's body z axis (the rocket's) is the guideway's x axis pitched by the
    /// take-off pitch, and its body x axis is the guideway's z axis (the pitch axis), for
    /// several inclinations and headings; the rail quaternion of a vertical rail is the
    /// identity (RocketPy: inclination 90 gives nutation 0).
    #[test]
    fn quaternion_axes_are_the_guideway_axes() {
        for &(te, h, pitch) in &[
            (0.5, 0.0, 0.0),
            (0.5, 1.2, -0.04),
            (1.3, 4.0, 0.02),
            (0.1, 3.0, 0.0),
        ] {
            let e = rocketpy_quaternion(te, h, pitch);
            close(e.iter().map(|x| x * x).sum::<f64>(), 1.0, 1e-15, "unit");
            let axis = rotate(e, [0.0, 0.0, 1.0]);
            let pitched = guideway_axes(te + pitch, h)[0];
            for i in 0..3 {
                close(axis[i], pitched[i], 1e-14, "rocket axis");
                close(
                    rotate(e, [1.0, 0.0, 0.0])[i],
                    guideway_axes(te, h)[2][i],
                    1e-14,
                    "pitch axis",
                );
            }
        }
        let e = rocketpy_quaternion(std::f64::consts::FRAC_PI_2, 0.0, 0.0);
        assert_eq!(e, [1.0, 0.0, 0.0, 0.0]);
        // Heading 90 deg (east), horizontal rail: the rocket's axis points east.
        let a = rotate(
            rocketpy_quaternion(0.0, std::f64::consts::FRAC_PI_2, 0.0),
            [0.0, 0.0, 1.0],
        );
        close(a[0], 1.0, 1e-15, "east");
    }

    /// The guideway axes are orthonormal and right-handed; the ENU state is the guideway
    /// state rotated (speed kept).
    #[test]
    fn frames_are_consistent() {
        let ax = guideway_axes(0.5, 2.0);
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        for i in 0..3 {
            for j in 0..3 {
                close(
                    dot(ax[i], ax[j]),
                    f64::from(u8::from(i == j)),
                    1e-15,
                    "orthonormal",
                );
            }
        }
        let c = [
            ax[0][1] * ax[1][2] - ax[0][2] * ax[1][1],
            ax[0][2] * ax[1][0] - ax[0][0] * ax[1][2],
            ax[0][0] * ax[1][1] - ax[0][1] * ax[1][0],
        ];
        for i in 0..3 {
            close(c[i], ax[2][i], 1e-15, "z = x cross y");
        }
        let p = Params {
            heading: 2.0,
            ..Params::default()
        };
        let s = tipoff::takeoff(&Params {
            n_v: 2,
            n_g: 2,
            ..p.clone()
        })
        .unwrap();
        let sol = initial_solution(&p, &s);
        let s = s.at_t_r;
        let v2 = sol[4] * sol[4] + sol[5] * sol[5] + sol[6] * sol[6];
        let g = s.zeta_dot - p.r1_d * s.theta_r.sin() * s.theta_r_dot;
        close(
            v2.sqrt(),
            (g * g + s.w_cg_dot * s.w_cg_dot).sqrt(),
            1e-12,
            "speed",
        );
        assert_eq!((sol[0], sol[11], sol[12]), (s.t, s.theta_r_dot, 0.0));
    }

    /// With a yaw: the rocket's axis (body z) is `cos(psi) cos(theta) x + cos(psi) sin(theta) y
    /// + sin(psi) z` in guideway axes, and the body rates of [`yawed_initial_solution`] are
    /// the ones the attitude changes at: `e' = e (0, w) / 2` against a central difference of
    /// the attitude along `theta_r + theta_r' t`, `psi_r + psi_r' t` (h = 1e-6 s: truncation
    /// `h^2 |e'''| / 6` ~ 1e-13, round-off `1e-16 / h` = 1e-10): 1e-9.
    #[test]
    fn yawed_attitude_and_body_rates() {
        let (te, h, th, ps, td, pd) = (1.3, 2.0, -0.03, 0.02, -0.4, 0.25);
        let e = rocketpy_attitude(te, h, th, ps);
        close(e.iter().map(|x| x * x).sum::<f64>(), 1.0, 1e-15, "unit");
        let ax = guideway_axes(te, h);
        let want = enu3(&ax, [ps.cos() * th.cos(), ps.cos() * th.sin(), ps.sin()]);
        let axis = rotate(e, [0.0, 0.0, 1.0]);
        for i in 0..3 {
            close(axis[i], want[i], 1e-14, "rocket axis");
        }
        // The rates as yawed_initial_solution writes them.
        let w = [td * ps.cos(), pd, td * ps.sin()];
        let dt = 1e-6;
        let at = |t: f64| rocketpy_attitude(te, h, th + td * t, ps + pd * t);
        let (a, b) = (at(dt), at(-dt));
        let [e0, e1, e2, e3] = e;
        // e (0, w) / 2.
        let prod = [
            -(e1 * w[0] + e2 * w[1] + e3 * w[2]) / 2.0,
            (e0 * w[0] + e2 * w[2] - e3 * w[1]) / 2.0,
            (e0 * w[1] + e3 * w[0] - e1 * w[2]) / 2.0,
            (e0 * w[2] + e1 * w[1] - e2 * w[0]) / 2.0,
        ];
        for i in 0..4 {
            close((a[i] - b[i]) / (2.0 * dt), prod[i], 1e-9, "e' = e w / 2");
        }
        // No yaw: the pitch plane's quaternion.
        let flat = rocketpy_attitude(te, h, th, 0.0);
        let pitch = rocketpy_quaternion(te, h, th);
        for i in 0..4 {
            close(flat[i], pitch[i], 0.0, "psi = 0");
        }
    }
}
