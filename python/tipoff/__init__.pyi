"""Type stubs of tipoff (written by python/write_stubs.py from the engine; do not edit)."""

import os
from typing import Any, Dict, Iterable, List, Mapping, NamedTuple, Optional, Tuple, Union

import numpy as np

__version__: str
OUTPUTS: Tuple[str, ...]

class SolveError(Exception):
    """A launch that could not be computed; the message says why, where and when."""

class OutOfRegime(SolveError):
    """A launch that left the model's validity regime (docs/REGIME.md): not a result."""
    check: str
    beam: Optional[str]
    value: float
    limit: float
    field: Optional[str]
    at: str
    t: Optional[float]
    phase: Optional[str]
    x: Optional[float]
    takeoff: Optional[Dict[str, Any]]

class Params:
    """One launch's parameters (Table 1 unless changed); see help(tipoff.Params)."""
    e_v_i_v: float  # default 12000000.0
    rho_v_a_v: float  # default 400.0
    xi_v: float  # default 0.03
    l_v: float  # default 4.0
    e_g_i_g: float  # default 12000000.0
    rho_g_a_g: float  # default 150.0
    xi_g: float  # default 0.03
    l_g: float  # default 8.0
    theta_e: float  # default 0.5
    d: float  # default 3.7
    r1_d: float  # default 2.5
    d_r: Optional[float]  # default None
    j: Optional[float]  # default None
    zeta_r: float  # default 0.1
    zeta_f: Optional[float]  # default None
    t_b: float  # default 0.1
    p_max: float  # default 70000.0
    g: float  # default 9.81
    n_v: int  # default 10
    n_g: int  # default 10
    rigid_vehicle: bool  # default False
    rigid_guideway: bool  # default False
    roots: str  # default 'paper'
    times: str  # default 'paper'
    vehicle_form: str  # default 'galerkin'
    pivot: str  # default 'printed'
    output_dt: float  # default 0.0001
    solver: Dict[str, Any]  # default {'method': 'esdirk547_fresh', 'rtol': 1e-06, 'atol': 1e-08, 'max_steps': 50000, 'baumgarte': 200.0, 'damped_mode_horizon': 0.0, 'max_events': 1000, 'chatter_speed': 0.001}
    regime: Dict[str, float]  # default {'max_deflection_ratio': 0.05, 'max_slope': 0.15, 'max_asin_argument': 0.15, 'max_abs_theta': 0.2617993877991494, 'max_aoa': 0.2617993877991494}
    thrust_curve: Optional[Dict[str, List[List[float]]]]  # default None
    thrust_scale: float  # default 1.0
    rail_stop: bool  # default False
    heading: float  # default 0.0
    thrust_offset: float  # default 0.0
    shoes: Union[str, Dict[str, str]]  # default 'captive'
    restitution: float  # default 0.0
    aero: Optional[Dict[str, float]]  # default None
    wind_speed: float  # default 0.0
    wind_from: float  # default 0.0
    air_density: float  # default 1.225
    e_g_i_g_lateral: Optional[float]  # default None
    def __init__(self, **params: Any) -> None: ...
    @classmethod
    def case1(cls) -> "Params": ...
    @classmethod
    def case2(cls) -> "Params": ...
    @classmethod
    def case3(cls) -> "Params": ...
    @classmethod
    def from_dict(cls, params: Mapping[str, Any]) -> "Params": ...
    def replace(self, **changes: Any) -> "Params": ...
    def to_dict(self) -> Dict[str, Any]: ...
    @property
    def derived(self) -> Dict[str, float]: ...

class Takeoff:
    """The take-off summary: every output of the study catalogue (units as the table's)."""
    status: str
    t_f: float  # [s] end of the two-shoe phase t_F
    t_r: float  # [s] take-off time t_R (rear shoe leaves)
    theta_deg: float  # [deg] pitch angle at t_R, vehicle formulation (Eq. 2.27)
    theta_dot_deg: float  # [deg/s] pitch rate at t_R, Eq. 2.28 as printed
    theta_dot_plain_deg: float  # [deg/s] pitch rate at t_R, plain time derivative of Eq. 2.27
    theta_r_deg: float  # [deg] rigid-body pitch theta_r at t_R
    theta_r_dot_deg: float  # [deg/s] rigid-body pitch rate at t_R
    theta_t_f_deg: float  # [deg] pitch angle at t_F, vehicle formulation (Eq. 2.27)
    theta_dot_t_f_deg: float  # [deg/s] pitch rate at t_F, Eq. 2.28
    theta_guideway_t_f_deg: float  # [deg] pitch angle at t_F, guideway formulation (chord of the guideway between the shoes; undefined in tip-off, so taken at t_F)
    theta_guideway_dot_t_f_deg: float  # [deg/s] rate of the guideway-formulation pitch angle at t_F
    speed_t_f: float  # [m/s] axial speed zeta' at t_F
    speed_t_r: float  # [m/s] axial speed zeta' at t_R (take-off speed)
    w_cg_t_r: float  # [m] transverse displacement of the centre of gravity at t_R (Eq. 2.25)
    w_cg_dot_t_r: float  # [m/s] transverse velocity of the centre of gravity at t_R (Eq. 2.26)
    min_lambda_1: float  # [N] smallest rear-shoe force (negative: the contact pulled)
    max_lambda_1: float  # [N] largest rear-shoe force
    min_lambda_2: float  # [N] smallest front-shoe force over the two-shoe phase
    max_lambda_2: float  # [N] largest front-shoe force over the two-shoe phase
    contact_pulled: bool  # a shoe force went negative: the rigid contact pulled, where a real shoe would lift off
    max_abs_theta_deg: float  # [deg] largest |pitch angle| over the launch
    t_max_abs_theta: float  # [s] time of the largest |pitch angle|
    max_drift: float  # [m] largest constraint residual max(|G_1|, |G_2|)
    steps: int  # [-] accepted integrator steps, both phases
    error_test_failures: int  # [-] rejected steps, both phases
    newton_iterations: int  # [-] Newton iterations, both phases
    newton_failures: int  # [-] Newton convergence failures, both phases
    linear_setups: int  # [-] Jacobian/LU set-ups, both phases
    rhs_evals: int  # [-] right-hand-side evaluations, both phases
    x_enu_t_r: float  # [m] CG east of the guideway's lower support at t_R
    y_enu_t_r: float  # [m] CG north of the guideway's lower support at t_R
    z_enu_t_r: float  # [m] CG height above the guideway's lower support at t_R
    vx_enu_t_r: float  # [m/s] CG velocity east at t_R
    vy_enu_t_r: float  # [m/s] CG velocity north at t_R
    vz_enu_t_r: float  # [m/s] CG velocity up at t_R
    cg_speed_t_r: float  # [m/s] CG speed at t_R (axial and transverse motion, rigid-body rotation about the rear shoe)
    attitude_deg_t_r: float  # [deg] rigid-body attitude above the horizontal at t_R: theta_e + theta_r (RocketPy's inclination of the body axis)
    lift_offs: int  # [-] lift-offs of resting shoes (a shoe force reaching zero)
    impacts: int  # [-] impacts and closures of resting shoes on the guideway
    t_first_lift_off: Optional[float]  # [s] time of the first lift-off (empty: none)
    max_gap: float  # [m] largest gap between a lifted shoe and the guideway (0: none lifted)
    max_impact_impulse: float  # [N s] largest impact impulse of a resting shoe (0: none)
    time_off_rear: float  # [s] time the rear shoe spent off the guideway's surface before t_R
    time_off_front: float  # [s] time the front shoe spent off the guideway's surface before t_F
    psi_deg: Optional[float]  # [deg] yaw angle at t_R (Eq. 2.27 in the yaw plane; to the right of the heading positive)
    psi_dot_deg: Optional[float]  # [deg/s] yaw rate at t_R (Eq. 2.28 in the yaw plane)
    max_abs_psi_deg: Optional[float]  # [deg] largest |yaw angle| over the launch
    aoa_t_r_deg: Optional[float]  # [deg] total angle of attack at t_R (the axis to the relative wind)
    aoa_pitch_t_r_deg: Optional[float]  # [deg] angle of attack at t_R in the pitch plane
    aoa_yaw_t_r_deg: Optional[float]  # [deg] angle of attack at t_R in the yaw plane
    airspeed_t_r: Optional[float]  # [m/s] axial airspeed at t_R, zeta' minus the wind along the rail
    normal_force_pitch_t_r: Optional[float]  # [N] aerodynamic normal force at t_R in the pitch plane (away from the guideway positive)
    normal_force_yaw_t_r: Optional[float]  # [N] aerodynamic normal force at t_R in the yaw plane (to the right positive)
    min_lateral_1: Optional[float]  # [N] smallest lateral force of the rear shoe (yaw plane; to the right positive)
    max_lateral_1: Optional[float]  # [N] largest lateral force of the rear shoe (yaw plane)
    min_lateral_2: Optional[float]  # [N] smallest lateral force of the front shoe over the two-shoe phase (yaw plane)
    max_lateral_2: Optional[float]  # [N] largest lateral force of the front shoe over the two-shoe phase (yaw plane)
    def __init__(self, values: Mapping[str, Any]) -> None: ...
    def to_dict(self) -> Dict[str, Any]: ...

class Launch:
    """One launch with its full history (simulate)."""
    params: Params
    takeoff: Takeoff
    history: Dict[str, np.ndarray]
    events: List[Dict[str, Any]]
    takeoff_state: Dict[str, Any]
    def __getitem__(self, column: str) -> np.ndarray: ...
    def __len__(self) -> int: ...
    def rocketpy_initial_solution(self) -> List[float]: ...
    def to_pandas(self) -> Any: ...
    def events_to_pandas(self) -> Any: ...

class Matrix(NamedTuple):
    output: str
    row_axis: str
    rows: np.ndarray
    column_axis: str
    columns: np.ndarray
    values: np.ndarray

class StudyResult:
    """What run_study ran and wrote."""
    out_dir: os.PathLike
    report: Dict[str, Any]
    metadata: Dict[str, Any]
    columns: Dict[str, np.ndarray]
    matrices: Dict[str, Matrix]
    stats: Optional[Dict[str, Any]]
    sensitivity: Optional[Dict[str, Any]]
    def table(self, pandas: Optional[bool] = ...) -> Any: ...

def takeoff(params: Params) -> Takeoff: ...
def simulate(params: Params) -> Launch: ...
def takeoff_many(
    designs: Union[Iterable[Params], Mapping[str, Any], Any],
    jobs: Optional[int] = ...,
    pandas: Optional[bool] = ...,
) -> Any: ...
def run_study(
    path: Union[str, os.PathLike],
    out: Union[str, os.PathLike, None] = ...,
    jobs: Optional[int] = ...,
    progress: bool = ...,
    force: bool = ...,
) -> StudyResult: ...
