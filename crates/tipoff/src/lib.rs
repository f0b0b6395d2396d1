//! # tipoff
//!
//! Tip-off dynamics of a vehicle (missile, sounding rocket, sled) leaving an inclined launcher:
//! an elastic free-free vehicle beam on two rigid-contact shoes, pushed by a prescribed thrust
//! along a simply-supported elastic guideway, as in Chou, Cheng & Huang, "Dynamic analyses of
//! a flexible vehicle moving along a flexible guideway considering the tip-off effect", IJSSD
//! 13(1) 1350009 (2013).
//!
//! Two phases: both shoes on the guideway until `t_F`, then rotation about the rear shoe
//! ("tip-off") until it leaves at `t_R`. The model is the paper's: Lagrangian with assumed
//! modes, contact multipliers by index reduction, adaptive stiff integration (diffsol). What a
//! launcher designer reads off is the pitch angle and pitch rate at take-off, the shoe loads,
//! and how they change with the design ([`Params`]).
//!
//! ```
//! use tipoff::{takeoff, Params};
//!
//! // Case 3 of the paper: Table 1, elastic vehicle on an elastic guideway, N = 10 modes.
//! let s = takeoff(&Params::case3()).expect("Table 1 is a valid launch");
//! assert!((s.t_r - 0.6876).abs() < 1e-4);
//! // Published: -2.3622 deg and -27.914 deg/s at t_R.
//! assert!((s.theta_deg() - -2.3622).abs() < 0.01 * 2.3622);
//! assert!((s.theta_dot_deg() - -27.914).abs() < 0.01 * 27.914);
//! println!("theta(t_R) = {:.4} deg, rate {:.3} deg/s", s.theta_deg(), s.theta_dot_deg());
//! ```
//!
//! A design outside the linear model's validity ([`regime`]: small deflections and slopes, a
//! moderate pitch) is an error, never a result. A guideway 120x softer than Table 1's sags
//! under the vehicle beyond the slope limit before the launch starts:
//!
//! ```
//! use tipoff::regime::{Beam, Check, Instant};
//! use tipoff::{takeoff, Params, SolveError};
//!
//! let soft = Params { e_g_i_g: 1e5, ..Params::default() };
//! match takeoff(&soft) {
//!     Err(SolveError::OutOfRegime(o)) => {
//!         assert_eq!(o.violation.check, Check::Slope(Beam::Guideway));
//!         assert_eq!(o.violation.at, Instant::StaticEquilibrium);
//!         assert!(o.violation.value > o.violation.limit);
//!         println!("{o}"); // out of regime: guideway elastic slope |dw/dx| = ... rad exceeds ...
//!     }
//!     other => panic!("expected out of regime, got {other:?}"),
//! }
//! ```
//!
//! Shoes are captive (two-sided, the paper's) by default; resting shoes lift off where their
//! force reaches zero and strike the guideway again ([`Shoes`], docs/MODEL.md). On a soft,
//! light guideway (`M_r = R_r = 5`) the captive rear shoe is pulled down with 4.9 kN in
//! tip-off; a resting one lifts off instead, and the take-off changes:
//!
//! ```
//! use tipoff::{takeoff, Params, Shoe, Shoes};
//!
//! let mut p = Params::default();
//! p.rho_g_a_g = p.m_v() / (5.0 * p.l_g); // mass ratio M_r = 5
//! p.e_g_i_g = p.e_v_i_v / 5.0; // rigidity ratio R_r = 5
//! let captive = takeoff(&p).unwrap();
//! assert!(captive.contact_pulled());
//! let resting = takeoff(&Params { shoes: Shoes::RESTING, ..p }).unwrap();
//! assert!(!resting.contact_pulled());
//! let first = resting.contact.events[0];
//! assert_eq!(first.shoe, Shoe::Rear);
//! assert!(first.t > resting.t_f); // in tip-off
//! println!(
//!     "captive {:.3} deg, resting {:.3} deg; rear shoe off for {:.4} s",
//!     captive.theta_deg(),
//!     resting.theta_deg(),
//!     resting.contact.time_off[0]
//! );
//! ```
//!
//! The crate does no I/O: it computes. The `sweep` crate runs studies over design grids.

pub mod aero;
mod contact;
pub mod error;
mod esdirk;
pub mod fields;
mod grid;
pub mod kinematics;
mod linsolve;
mod model;
pub mod modes;
pub mod output;
mod param_error;
pub mod params;
pub mod reference;
pub mod regime;
mod rosenbrock;
mod solve;
mod stepper;
mod tableaus;
mod validate;

pub use aero::{Aero, WindComponents};
pub use error::{OutOfRegime, ParamError, SolveError};
pub use kinematics::Kinematics;
pub use modes::RootChoice;
pub use output::{
    ContactEvent, ContactLog, Contacts, EventKind, Extremum, Phase, Sample, Shoe, Solution, Stats,
    Summary, WindSummary,
};
pub use param_error::Num;
pub use params::{
    Method, Model, Params, PivotTerm, Rigid, ShoeKind, Shoes, SolverOptions, ThrustCurve,
    TimeConvention, VehicleForm, DEFAULT_CHATTER_SPEED, DEFAULT_MAX_EVENTS, MAX_SAMPLES,
};
pub use regime::{Regime, Violation};
pub use solve::{check_rest, simulate, takeoff};
