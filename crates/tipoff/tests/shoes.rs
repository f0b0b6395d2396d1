//! Resting shoes: shoes that lift off where their force reaches zero, move freely
//! while the gap is open and strike the guideway again (docs/MODEL.md, "Shoes that lift
//! off"). Every expected number names its source; every tolerance says why. The impact law
//! itself (a hand-computed rigid vehicle, the energy lost against the restitution law) is
//! tested beside the code, in `model.rs`.

use tipoff::{
    simulate, takeoff, ContactEvent, EventKind, Model, Params, Rigid, Shoe, ShoeKind, Shoes,
    SolveError, Summary,
};

fn run(p: &Params) -> Summary {
    takeoff(p).unwrap_or_else(|e| panic!("launch failed: {e}"))
}

/// A point of the Figs. 17-18 grid (`studies/mass_rigidity.toml`): only the guideway changes,
/// `rho_g A_g = m_v / (M_r L_g)`, `E_g I_g = E_v I_v / R_r`.
fn grid_point(m_r: f64, r_r: f64) -> Params {
    let mut p = Params::default();
    p.rho_g_a_g = p.m_v() / (m_r * p.l_g);
    p.e_g_i_g = p.e_v_i_v / r_r;
    p
}

fn resting(p: &Params) -> Params {
    Params {
        shoes: Shoes::RESTING,
        ..p.clone()
    }
}

/// Resting shoes on designs whose shoe forces never go negative are captive shoes: the same
/// launch to 1e-12 (the acceptance bound; nothing differs but the watching of the forces, which
/// does not touch the integration, so the numbers are in fact the same bits). Case 3 (E.E.,
/// smallest rear-shoe force 160 N), the pseudo-rigid R.E. of Case 2 and the truly rigid
/// R.R. with the printed pivot term; the full histories too. (Not Yao & Zhang's R.R.: with the
/// full pivot term its captive rear shoe is pulled with 137 N just before `t_R`, and a resting
/// one lifts off at 0.6831 s.) And the pseudo-rigid R.R. of Case 1, whose release at `t_F`
/// rings the stiff modes at ~2.4e6 rad/s: its rear force stays above 2 165 N (at rtol 1e-10,
/// resting shoes, no lift-off); a force check only in the steps holding a grid point, or
/// near a zero, let the dense output's rear force go negative there (review of session 14:
/// ten spurious lift-offs and closures between 0.513635 and 0.513645 s, gaps below 1e-16 m,
/// smallest rear force 0 instead of 2 165.5 N).
#[test]
fn resting_shoes_that_never_unload_are_captive_shoes() {
    for (name, p) in [
        ("Case 3", Params::case3()),
        ("Case 2", Params::case2()),
        ("Case 1", Params::case1()),
        (
            "R.R.",
            Params::case3().with_model(Model::RigidRigid, Rigid::True),
        ),
    ] {
        let captive = run(&p);
        assert!(
            captive.min_lambda_1.value > 0.0 && captive.min_lambda_2.value > 0.0,
            "{name}: the precondition, forces > 0: {} / {} N",
            captive.min_lambda_1.value,
            captive.min_lambda_2.value
        );
        let rest = run(&resting(&p));
        assert!(rest.contact.is_quiet(), "{name}: {:?}", rest.contact.events);
        for ((what, a), (_, b)) in captive.fields().zip(rest.fields()) {
            let r = (a - b).abs() / a.abs().max(1e-300);
            assert!(
                r <= 1e-12,
                "{name} {what}: captive {a}, resting {b} ({r:.1e})"
            );
        }
        assert_eq!(captive.stats(), rest.stats(), "{name}: the same steps");
        let (hc, hr) = (simulate(&p).unwrap(), simulate(&resting(&p)).unwrap());
        assert_eq!(hc.history.len(), hr.history.len(), "{name}: history length");
        for (a, b) in hc.history.iter().zip(&hr.history) {
            assert_eq!(
                (a.t, a.theta, a.lambda_1),
                (b.t, b.theta, b.lambda_1),
                "{name}"
            );
        }
    }
}

/// A closed-form lift-off: truly rigid bodies, so both shoes hold the vehicle at `y_r =
/// theta_r = 0` and the shoe forces follow from statics alone: `lambda_1 + lambda_2 = m g
/// cos(theta_E)` and, about the CG, `r_2 d lambda_2 - r_1 d lambda_1 + P(t) e = 0` (the
/// thrust offset's moment; the printed pivot term vanishes at `theta_r = 0`), so `lambda_2 =
/// (r_1 d m g cos(theta_E) - P(t) e) / d`. On the ramp `P = P_max t / t_b` the front shoe
/// unloads at `t* = t_b r_1 d m g cos(theta_E) / (e P_max)`: 0.0983895 s for Table 1 with
/// `e` = 0.5 m (34 436 N m against 35 000 N m at the plateau). The acceptance bound is 1e-8 s;
/// the event is bracketed to 1e-12 s and the forces are exact here (statics), so 1e-8 s holds with
/// the default tolerances. After it the vehicle turns nose-up about the rear shoe (the
/// moment keeps growing to `t_b`, then stays above the weight's), so the front never
/// returns: one lift-off, no impact, the front off from `t*` to `t_F`.
#[test]
fn rigid_front_shoe_lifts_off_at_the_closed_form_instant() {
    let p = Params {
        thrust_offset: 0.5,
        shoes: Shoes::RESTING,
        ..Params::case3().with_model(Model::RigidRigid, Rigid::True)
    };
    let (m, g) = (p.m_v(), p.g);
    let weight_moment = p.r1_d * m * g * p.theta_e.cos();
    let t_star = p.t_b * weight_moment / (p.thrust_offset * p.p_max);
    assert!((t_star - 0.0983895).abs() < 1e-7, "t* = {t_star}");
    let sol = simulate(&p).unwrap_or_else(|e| panic!("{e}"));
    let s = &sol.summary;
    let c = &s.contact;
    assert_eq!((c.lift_offs, c.impacts), (1, 0), "{:?}", c.events);
    let lift = c.events[0];
    assert_eq!((lift.shoe, lift.kind), (Shoe::Front, EventKind::LiftOff));
    let err = (lift.t - t_star).abs();
    assert!(
        err <= 1e-8,
        "lift-off at {} s, closed form {t_star} s ({err:.1e} s)",
        lift.t
    );
    assert_eq!(c.t_first_lift_off, Some(lift.t));
    assert!(
        (c.time_off[1] - (s.t_f - lift.t)).abs() <= 1e-12,
        "front off {} s, t_F - t* = {} s",
        c.time_off[1],
        s.t_f - lift.t
    );
    assert_eq!(c.time_off[0], 0.0, "the rear shoe never lifts");
    // Before t*: the front force is the closed form (statics; round-off of forces ~1e4 N).
    for smp in sol.history.iter().filter(|x| x.t > 0.0 && x.t < t_star) {
        let thrust = p.p_max * smp.t / p.t_b;
        let want = (weight_moment - thrust * p.thrust_offset) / p.d;
        assert!(
            (smp.lambda_2 - want).abs() <= 1e-8 * m * g,
            "lambda_2({}) = {} N, statics {want} N",
            smp.t,
            smp.lambda_2
        );
        assert!(smp.on.front && smp.on.rear);
    }
    // After it: the front is off (no force), its gap opens, the rear bears.
    let after: Vec<_> = sol
        .history
        .iter()
        .filter(|x| x.t > lift.t && x.phase == tipoff::Phase::TwoShoe)
        .collect();
    assert!(
        after.len() > 100,
        "{} samples after the lift-off",
        after.len()
    );
    for w in after.windows(2) {
        assert!(!w[1].on.front && w[1].on.rear && w[1].lambda_2 == 0.0);
        assert!(
            w[1].g_2 >= w[0].g_2,
            "the gap opens: {} then {}",
            w[0].g_2,
            w[1].g_2
        );
    }
    assert!(s.min_lambda_1.value > 0.0, "the rear shoe bears throughout");
    // The largest gap is the front's at t_F (the last two-shoe sample: it is gone after).
    let gap = c.max_gap.expect("a gap");
    assert!((gap.value - s.at_t_f.g_2).abs() <= 1e-15 && gap.t == s.t_f);
}

/// The event instants converge as the integration tolerance tightens: against `rtol =
/// 1e-11` (`atol = rtol / 100`; its events are within 1.2e-12 s of those at 1e-12, measured),
/// each event of three grid points that lift off (the rear shoe in tip-off, one with a
/// re-contact) is within `2 rtol x 1 s` (measured with the default integrator: at most 0.36
/// rtol x 1 s), and from rtol 1e-6 to 1e-10 every event gains at least three decades
/// (measured: 1 360x to 9.5e4x). Not a decade per two decades of rtol: the re-contact of
/// `(M_r, R_r) = (1, 1.5)` sits 2.7e-10 s and 2.2e-10 s early at rtol 1e-6 and 1e-8 (1e-4 of
/// the first bound; its lift-off converges 100x a step there) before it drops to 2e-13 s.
#[test]
fn event_times_converge_with_the_tolerance() {
    let at = |p: &Params, rtol: f64| {
        let mut p = resting(p);
        p.solver.rtol = rtol;
        p.solver.atol = rtol * 1e-2;
        run(&p).contact.events
    };
    for (m_r, r_r, count) in [(0.1, 0.1, 4), (5.0, 5.0, 1), (1.0, 1.5, 2)] {
        let p = grid_point(m_r, r_r);
        let reference = at(&p, 1e-11);
        assert_eq!(
            reference.len(),
            count,
            "M_r {m_r}, R_r {r_r}: {reference:?}"
        );
        let mut first: Option<Vec<f64>> = None;
        for rtol in [1e-6, 1e-8, 1e-10] {
            let events = at(&p, rtol);
            let kinds = |e: &[ContactEvent]| e.iter().map(|x| (x.shoe, x.kind)).collect::<Vec<_>>();
            assert_eq!(
                kinds(&events),
                kinds(&reference),
                "M_r {m_r}, R_r {r_r}, rtol {rtol:e}"
            );
            let errs: Vec<f64> = events
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a.t - b.t).abs())
                .collect();
            for (i, e) in errs.iter().enumerate() {
                assert!(
                    *e <= 2.0 * rtol,
                    "M_r {m_r}, R_r {r_r}, rtol {rtol:e}: event {i} off by {e:.2e} s"
                );
            }
            if let (Some(first), true) = (&first, rtol == 1e-10) {
                for (i, (e, p)) in errs.iter().zip(first).enumerate() {
                    assert!(*e <= p / 1e3, "M_r {m_r}, R_r {r_r}, rtol {rtol:e}: event {i}: {e:.2e} s, at rtol 1e-6 {p:.2e} s");
                }
            }
            first.get_or_insert(errs);
        }
    }
}

/// Where a captive rear shoe is pulled (the rail holds the vehicle down with up to 1.5 kN at
/// M_r = R_r = 0.1), a resting one lifts off instead: never a negative force, a gap >= 0
/// while off (down to the drift the held constraint left, 1e-9 m), no force while off, and
/// the time off is the sum of the off intervals.
#[test]
fn resting_shoes_lift_off_where_captive_ones_pull() {
    let p = grid_point(0.1, 0.1);
    let captive = run(&p);
    assert!(captive.contact_pulled() && captive.min_lambda_1.value < -1000.0);
    let sol = simulate(&resting(&p)).unwrap_or_else(|e| panic!("{e}"));
    let s = &sol.summary;
    assert!(
        !s.contact_pulled(),
        "min forces {} / {}",
        s.min_lambda_1.value,
        s.min_lambda_2.value
    );
    let c = &s.contact;
    assert!(c.lift_offs >= 1 && c.t_first_lift_off.is_some());
    let mut off = 0.0;
    let mut since = None;
    for e in &c.events {
        assert_eq!(e.shoe, Shoe::Rear, "the front never lifts here: {e:?}");
        match e.kind {
            EventKind::LiftOff => since = Some(e.t),
            EventKind::Closure => off += e.t - since.take().expect("closed after a lift-off"),
            EventKind::Impact => panic!("plastic by default: {e:?}"),
        }
    }
    if let Some(t) = since {
        off += s.t_r - t;
    }
    assert!(
        (c.time_off[0] - off).abs() <= 1e-12,
        "time off {} vs {off}",
        c.time_off[0]
    );
    let mut max_gap: f64 = 0.0;
    for x in &sol.history {
        assert!(
            x.lambda_1 >= 0.0 && x.lambda_2 >= 0.0,
            "t = {}: {} / {}",
            x.t,
            x.lambda_1,
            x.lambda_2
        );
        if !x.on.rear {
            assert_eq!(x.lambda_1, 0.0);
            assert!(x.g_1 >= -1e-9, "t = {}: gap {}", x.t, x.g_1);
            max_gap = max_gap.max(x.g_1);
        }
    }
    assert_eq!(
        c.max_gap.map(|g| g.value),
        Some(max_gap),
        "the largest gap is the history's"
    );
}

/// With restitution the shoe bounces: every impact sends it off at `-e` times its approach
/// velocity (1e-9 relative: the impulse is solved exactly, the velocities then re-evaluated),
/// the bounces die out geometrically and the last one, slower than `solver.chatter_speed`,
/// closes the contact (velocity after 0 to round-off).
#[test]
fn bounces_follow_the_restitution_and_end_in_a_closure() {
    let e = 0.5;
    let p = Params {
        restitution: e,
        ..resting(&grid_point(0.1, 0.1))
    };
    let s = run(&p);
    let events = &s.contact.events;
    let impacts: Vec<_> = events
        .iter()
        .filter(|x| x.kind == EventKind::Impact)
        .collect();
    assert!(impacts.len() >= 5, "{events:?}");
    for x in &impacts {
        assert!(x.velocity_before < 0.0);
        let want = -e * x.velocity_before;
        assert!((x.velocity_after - want).abs() <= 1e-9 * want, "{x:?}");
        assert!(x.impulse > 0.0, "the guideway pushes: {x:?}");
    }
    for x in events.iter().filter(|x| x.kind == EventKind::Closure) {
        assert!(x.velocity_before.abs() < p.solver.chatter_speed, "{x:?}");
        assert!(x.velocity_after.abs() <= 1e-12, "{x:?}");
    }
    let closures = events
        .iter()
        .filter(|x| x.kind == EventKind::Closure)
        .count();
    assert!(closures >= 1, "{events:?}");
    assert_eq!(s.contact.impacts, impacts.len() + closures);
    assert_eq!(
        s.contact.max_impact_impulse,
        impacts.iter().map(|x| x.impulse).fold(0.0, f64::max)
    );
}

/// More events than `solver.max_events` is an error that says so, with the instant and the
/// last event; a cap the launch stays under changes nothing.
#[test]
fn the_event_cap_is_a_clear_error() {
    let mut p = Params {
        restitution: 0.5,
        ..resting(&grid_point(0.1, 0.1))
    };
    let all = run(&p).contact.events.len();
    p.solver.max_events = 3;
    match takeoff(&p) {
        Err(SolveError::TooManyEvents {
            t,
            max_events,
            last,
            ..
        }) => {
            assert_eq!(max_events, 3);
            assert!(
                t > 0.5 && last.contains("rear shoe"),
                "t = {t}, last: {last}"
            );
            let msg = takeoff(&p).unwrap_err().to_string();
            assert!(msg.contains("solver.max_events = 3"), "{msg}");
        }
        other => panic!("expected TooManyEvents, got {other:?}"),
    }
    p.solver.max_events = all;
    assert_eq!(run(&p).contact.events.len(), all);
}

/// Per shoe: where only the rear shoe unloads, a resting rear shoe with a captive front is
/// what both resting give, and a resting front with a captive rear is the captive launch.
#[test]
fn per_shoe_kinds() {
    let p = grid_point(0.1, 0.1);
    let both = run(&resting(&p));
    let rear_only = run(&Params {
        shoes: Shoes {
            rear: ShoeKind::Resting,
            front: ShoeKind::Captive,
        },
        ..p.clone()
    });
    // Debug text: the summaries hold NaN (the guideway pitch in tip-off), which `==` refuses.
    let same = |a: &Summary, b: &Summary| format!("{a:?}") == format!("{b:?}");
    assert!(same(&both, &rear_only));
    let front_only = run(&Params {
        shoes: Shoes {
            rear: ShoeKind::Captive,
            front: ShoeKind::Resting,
        },
        ..p.clone()
    });
    assert!(same(&front_only, &run(&p)));
}

/// Hard designs the random probe (`examples/shoe_probe.rs`) turned up, each given by its
/// parameters and named by its point number in the seeded run that drew it: the contact
/// sequence it sets up and what must hold through it.
mod probe_designs {
    use super::*;
    use tipoff::{Method, Solution, SolverOptions};

    /// Every force of a resting shoe non-negative, and every lifted shoe at most `slack`
    /// below the guideway.
    fn check_gaps(name: &str, sol: &Solution, p: &Params, slack: f64) {
        for x in &sol.history {
            for (k, on, g, lambda) in [
                (0, x.on.rear, x.g_1, x.lambda_1),
                (1, x.on.front, x.g_2, x.lambda_2),
            ] {
                assert!(
                    lambda >= 0.0 || p.shoes.kind(k) == ShoeKind::Captive,
                    "{name}: t = {}: force {lambda} N",
                    x.t
                );
                if !on && (k == 0 || x.phase == tipoff::Phase::TwoShoe) {
                    assert!(
                        g >= -slack,
                        "{name}: t = {}: shoe {k} {g} m into the guideway",
                        x.t
                    );
                }
            }
        }
    }

    /// Point 188: the front lifts off while the rear is off and closing. The rear's gap
    /// reference stays where it lifted off across the front's event, so its impact is seen
    /// (with the reference reset at that event the rear would sink 2.8 cm into the guideway
    /// unseen).
    #[test]
    fn a_lifted_shoe_is_watched_across_the_other_shoes_events() {
        let p = Params {
            e_v_i_v: 1404535.4468158123,
            rho_v_a_v: 754.7474619050548,
            xi_v: 0.0965456700218934,
            e_g_i_g: 2117373.3347135927,
            rho_g_a_g: 492.0762590969389,
            xi_g: 0.006274929535121654,
            l_g: 6.447998479433527,
            theta_e: 0.24295165557500759,
            d: 1.0459013693083359,
            r1_d: 0.9466192189592879,
            t_b: 0.0716028650085534,
            p_max: 74852.48578814915,
            restitution: 0.23612150271491172,
            n_v: 13,
            n_g: 5,
            shoes: Shoes::RESTING,
            solver: SolverOptions {
                rtol: 1e-9,
                atol: 1e-11,
                ..SolverOptions::default()
            },
            ..Params::default()
        };
        let sol = simulate(&p).unwrap_or_else(|e| panic!("{e}"));
        let c = &sol.summary.contact;
        assert!(
            c.events.iter().any(|e| e.shoe == Shoe::Front)
                && c.events.iter().any(|e| e.shoe == Shoe::Rear)
        );
        // The gap is resolved to the positions' tolerance (docs/MODEL.md, "Shoes that lift
        // off").
        check_gaps("point 188", &sol, &p, p.solver.atol + 1e-8);
    }

    /// Point 584: a closure of the resting rear shoe would pull the captive front. A captive
    /// shoe keeps its contact through every impact (lifted off, it would be watched by
    /// nothing and end 7.2 cm inside the guideway).
    #[test]
    fn a_captive_shoe_is_never_lifted() {
        let p = Params {
            e_v_i_v: 3345480.8776086494,
            rho_v_a_v: 280.51616028894216,
            xi_v: 0.01924586702838045,
            e_g_i_g: 1967316.2397497785,
            rho_g_a_g: 273.2807589085879,
            xi_g: 0.04941678470509447,
            l_g: 10.805605711790939,
            theta_e: 1.1443630810819667,
            d: 2.1336406725554946,
            r1_d: 1.9412230901337066,
            t_b: 0.12363106278032142,
            p_max: 80695.06528304424,
            n_v: 16,
            n_g: 3,
            shoes: Shoes {
                rear: ShoeKind::Resting,
                front: ShoeKind::Captive,
            },
            solver: SolverOptions {
                rtol: 0.001,
                atol: 1e-5,
                ..SolverOptions::default()
            },
            ..Params::default()
        };
        let sol = simulate(&p).unwrap_or_else(|e| panic!("{e}"));
        assert!(sol.summary.contact.impacts > 0);
        assert!(sol
            .summary
            .contact
            .events
            .iter()
            .all(|e| e.shoe == Shoe::Rear));
        for x in sol
            .history
            .iter()
            .filter(|x| x.phase == tipoff::Phase::TwoShoe)
        {
            assert!(x.on.front, "t = {}: the captive front is off", x.t);
        }
        // At rtol = 1e-3 the gap is resolved to what the positions' error allows, beyond
        // `atol` (docs/MODEL.md, "Shoes that lift off": the random probe's worst at this
        // tolerance, 6.6e-5 m; the default integrator gives 1.0e-5 m here): three orders
        // below the 7.2 cm of a lifted captive shoe.
        check_gaps("point 584", &sol, &p, 6.6e-5);
    }

    /// Point 179: the static equilibrium needs the resting rear shoe to pull with 229 N (the
    /// CG sits 3.8 cm behind the front shoe on a soft, heavy guideway). There is no state
    /// for such a launch to start from: a clear error (not a start with a negative force and
    /// a lift-off at t = 0).
    #[test]
    fn a_vehicle_that_does_not_rest_on_its_shoes_is_refused() {
        let p = Params {
            e_v_i_v: 8939226.384278798,
            rho_v_a_v: 200.73919526779252,
            xi_v: 0.07742708529767636,
            e_g_i_g: 320560.50243332505,
            rho_g_a_g: 1205.1160412000506,
            xi_g: 0.07190999921190919,
            l_g: 13.030584729953837,
            theta_e: 0.5573258999634604,
            d: 1.3853533177320334,
            r1_d: 1.3476554039295918,
            t_b: 0.08108388675543156,
            p_max: 97970.16180685505,
            n_v: 12,
            n_g: 17,
            shoes: Shoes {
                rear: ShoeKind::Resting,
                front: ShoeKind::Captive,
            },
            solver: SolverOptions {
                method: Method::Esdirk547,
                ..SolverOptions::default()
            },
            ..Params::default()
        };
        match takeoff(&p) {
            Err(SolveError::NotAtRest { shoe, pull }) => {
                assert_eq!(shoe, Shoe::Rear);
                assert!((pull - 229.43).abs() < 0.01, "pull {pull} N");
                let msg = takeoff(&p).unwrap_err().to_string();
                assert!(
                    msg.contains("rear shoe") && msg.contains("captive"),
                    "{msg}"
                );
            }
            other => panic!("expected NotAtRest, got {other:?}"),
        }
        // `check_rest` finds the same without integrating, as the shoes' parameter error.
        let e = tipoff::check_rest(&p).unwrap_err();
        assert_eq!(e.field, "shoes");
        assert!(e.rule.contains("does not rest on its shoes"), "{e}");
        // The same design with a captive rear shoe is a launch.
        let captive = Params {
            shoes: Shoes::CAPTIVE,
            ..p
        };
        assert_eq!(tipoff::check_rest(&captive), Ok(()));
        assert!(run(&captive).at_t_f.lambda_1.is_finite());
    }

    /// Point 57 (TR-BDF2): after a lift-off at the drift level the dense output's gap and
    /// velocity disagree at 1e-9, and the gap is found closed while the shoe moves away. That
    /// is a touch-down (if the shoe would bear) or a graze (no event); taken for closures,
    /// they would alternate with lift-offs every 1e-12 s until the event cap.
    #[test]
    fn grazing_contact_does_not_chatter() {
        let p = Params {
            e_v_i_v: 38508555.112081185,
            rho_v_a_v: 689.6749756976764,
            xi_v: 0.004754210047270746,
            e_g_i_g: 947041438.786947,
            rho_g_a_g: 327.113247978988,
            xi_g: 0.0633555398649918,
            l_g: 4.049182449039854,
            theta_e: 1.3181708623373267,
            d: 1.068333757787466,
            r1_d: 1.0390108274091017,
            t_b: 0.028528313528095886,
            p_max: 142048.51781397278,
            n_v: 14,
            n_g: 14,
            shoes: Shoes::RESTING,
            solver: SolverOptions {
                method: Method::TrBdf2,
                ..SolverOptions::default()
            },
            ..Params::default()
        };
        let s = run(&p);
        assert!(
            s.contact.events.len() < 50,
            "{} events",
            s.contact.events.len()
        );
        assert!(!s.contact_pulled());
    }

    /// Point 19: a rocking vehicle -- the rear closes and the front lifts, the front closes
    /// and the rear lifts, ever slower. When the shoe a slow closure would lift leaves slower
    /// than the chattering speed too, both close (resolved one strike at a time, the rocking
    /// reaches the event cap within 2e-4 s).
    #[test]
    fn rocking_chatter_closes_both_shoes() {
        let p = Params {
            e_v_i_v: 1604656.448460762,
            rho_v_a_v: 381.170026442355,
            xi_v: 0.01203264296812906,
            e_g_i_g: 118253.48972022333,
            rho_g_a_g: 1935.6240088279915,
            xi_g: 0.08005288785824452,
            l_g: 6.401285228589212,
            theta_e: 0.42657635452177556,
            d: 2.948009160385971,
            r1_d: 0.12234565720626554,
            t_b: 0.03844915775242819,
            p_max: 75496.3975569038,
            thrust_offset: -0.31345696768960196,
            n_v: 6,
            n_g: 13,
            shoes: Shoes::RESTING,
            ..Params::default()
        };
        // It leaves the regime later (the guideway's slope, 1.002x its limit, in tip-off):
        // the events up to there are what is checked.
        match takeoff(&p) {
            Err(SolveError::OutOfRegime(o)) => {
                assert!(o.then.is_none(), "then {:?}", o.then);
                let s = o.summary.expect("the summary computed anyway");
                assert!(
                    s.contact.events.len() < 100,
                    "{} events",
                    s.contact.events.len()
                );
                let both = s.contact.events.iter().any(|e| e.shoe == Shoe::Front)
                    && s.contact.events.iter().any(|e| e.shoe == Shoe::Rear);
                assert!(both);
                // The closures that kept both shoes on: the kept shoe's small pull is logged,
                // at the striking shoe's instant, within m_v x chatter_speed (docs/MODEL.md).
                let pulls: Vec<_> = s
                    .contact
                    .events
                    .iter()
                    .filter(|e| e.impulse < 0.0)
                    .collect();
                assert!(!pulls.is_empty(), "{:?}", s.contact.events);
                for e in pulls {
                    assert_eq!(e.kind, EventKind::Closure);
                    assert!(e.impulse.abs() <= p.m_v() * p.solver.chatter_speed, "{e:?}");
                    let paired =
                        |o: &&ContactEvent| o.t == e.t && o.shoe != e.shoe && o.impulse > 0.0;
                    assert!(s.contact.events.iter().any(|o| paired(&o)), "{e:?}");
                }
            }
            other => panic!("expected out of regime (guideway slope), got {other:?}"),
        }
    }
}
