"""Launches: :func:`takeoff`, :func:`simulate`, :func:`takeoff_many`."""

from __future__ import annotations

from typing import Any, Dict, Iterable, List, Mapping, Optional, Union

import numpy as np

from . import _native
from ._arrays import decode_all
from ._params import Params


class Takeoff:
    """The take-off summary of one launch: every output of the study catalogue
    (``tipoff.OUTPUTS``, the study table's column names and units: angles in deg, deg/s, the
    rest SI) as an attribute: ``s.theta_deg``, ``s.theta_dot_deg``, ``s.t_r``, ``s.steps``...
    ``None`` where the quantity is undefined (``t_first_lift_off`` without a lift-off)."""

    __slots__ = ("_values",)

    #: Always ``"ok"``: a launch that is not ok raises instead.
    status = "ok"

    def __init__(self, values: Mapping[str, Any]) -> None:
        object.__setattr__(self, "_values", dict(values))

    def to_dict(self) -> Dict[str, Any]:
        """Every output by name, in the catalogue's order."""
        return dict(self._values)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return self._values[name]
        except KeyError:
            raise AttributeError(f"Takeoff has no output `{name}`") from None

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Takeoff is read-only")

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self._values))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Takeoff):
            return NotImplemented
        return self._values == other._values

    __hash__ = None  # type: ignore[assignment]

    def __reduce__(self):
        return (Takeoff, (self._values,))

    def __repr__(self) -> str:
        v = self._values
        return (
            f"Takeoff(theta_deg={v['theta_deg']!r}, theta_dot_deg={v['theta_dot_deg']!r}, "
            f"t_r={v['t_r']!r}, speed_t_r={v['speed_t_r']!r})"
        )


def _params(params: Any) -> Params:
    if not isinstance(params, Params):
        raise TypeError(f"expected tipoff.Params, not {type(params).__name__}")
    return params


def takeoff(params: Params) -> Takeoff:
    """Launch ``params`` and return the take-off summary (no history: the fast path).

    The numbers are the study table's (``sweep run``), bit for bit. Raises
    :class:`tipoff.OutOfRegime` for a launch that leaves the model's validity regime (with
    the check, value, limit and time; the values computed anyway in ``.takeoff``),
    :class:`tipoff.SolveError` for one that cannot be integrated, and ``ValueError`` for
    resting shoes on a design that does not rest on them. The interpreter is released while
    the launch runs.
    """
    return Takeoff(_native.takeoff(_params(params)._native))


class Launch:
    """One launch with its full history (:func:`simulate`).

    Attributes: ``takeoff`` (the :class:`Takeoff` summary, equal to :func:`takeoff`'s),
    ``history`` (a dict of numpy arrays on the output grid, SI units and rad: ``t``,
    ``phase`` (``"two_shoe"``/``"tip_off"``), ``zeta``, ``zeta_dot``, ``theta_r``,
    ``theta_r_dot``, ``theta``, ``theta_dot``, ``theta_dot_plain``, ``theta_guideway``,
    ``theta_guideway_dot``, ``w_cg``, ``w_cg_dot``, ``lambda_1``, ``lambda_2``, ``g_1``,
    ``g_2``, ``rear_on``, ``front_on``), ``events`` (the lift-offs and impacts of resting
    shoes, dicts in time order), ``params``, and ``takeoff_state`` (the document
    ``takeoff.json`` holds: the take-off state in the guideway frame, ENU and RocketPy's).
    """

    __slots__ = ("params", "takeoff", "history", "events", "takeoff_state", "_initial")

    def __init__(self, params: Params, raw: Mapping[str, Any]) -> None:
        self.params = params
        self.takeoff = Takeoff(raw["takeoff"])
        self.history: Dict[str, np.ndarray] = decode_all(raw["history"])
        self.events: List[Dict[str, Any]] = list(raw["events"])
        self.takeoff_state: Dict[str, Any] = raw["takeoff_state"]
        self._initial = list(raw["initial_solution"])

    def __getitem__(self, column: str) -> np.ndarray:
        """A history column: ``launch["theta"]``."""
        return self.history[column]

    def __len__(self) -> int:
        return len(self.history["t"])

    def rocketpy_initial_solution(self) -> List[float]:
        """The take-off state as RocketPy's ``initial_solution``: ``[t, x, y, z, vx, vy, vz,
        e0, e1, e2, e3, w1, w2, w3]`` (ENU position and velocity of the CG, the attitude's
        Euler parameters, the body rates) at ``t_R``, for ``rocketpy.Flight(...,
        initial_solution=launch.rocketpy_initial_solution())``. ``z`` is above the guideway's
        lower support: add the launch site's elevation."""
        return list(self._initial)

    def to_pandas(self):
        """The history as a pandas DataFrame, one row per sample (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self.history)

    def events_to_pandas(self):
        """The contact events as a pandas DataFrame (needs pandas)."""
        import pandas as pd

        cols = ["t", "shoe", "kind", "velocity_before", "velocity_after", "impulse", "energy_lost"]
        return pd.DataFrame(self.events, columns=cols)

    def __repr__(self) -> str:
        return f"Launch({len(self)} samples, {len(self.events)} events, {self.takeoff!r})"


def simulate(params: Params) -> Launch:
    """Launch ``params`` and keep the full time history (on ``params.output_dt``'s grid,
    plus ``t_F`` and ``t_R``): a :class:`Launch`. Raises as :func:`takeoff`."""
    p = _params(params)
    return Launch(p, _native.simulate(p._native))


Design = Union[Iterable[Params], Mapping[str, Any]]


def _designs(designs: Any):
    """A list of Params and the index of the result: a list or iterable of Params, a pandas
    DataFrame of parameter columns (one design per row), or a mapping of columns."""
    if hasattr(designs, "to_dict") and hasattr(designs, "columns") and hasattr(designs, "index"):
        rows = designs.to_dict("records")
        return [_row(i, r) for i, r in zip(designs.index, rows)], designs.index
    if isinstance(designs, Mapping):
        names = list(designs)
        cols = [list(np.asarray(designs[n]).tolist()) for n in names]
        lengths = {len(c) for c in cols}
        if len(lengths) > 1:
            raise ValueError(f"the columns have different lengths: {sorted(lengths)}")
        rows = [dict(zip(names, vals)) for vals in zip(*cols)]
        return [_row(i, r) for i, r in enumerate(rows)], None
    out = []
    for i, p in enumerate(designs):
        if not isinstance(p, Params):
            raise TypeError(f"design {i}: expected tipoff.Params, not {type(p).__name__}")
        out.append(p)
    return out, None


def _missing(v: Any) -> bool:
    return v is None or (isinstance(v, float) and v != v)


def _row(index: Any, row: Mapping[str, Any]) -> Params:
    """The design of one row; an empty cell (``None``, ``NaN``) leaves its parameter at the
    default."""
    try:
        return Params(**{str(k): v for k, v in row.items() if not _missing(v)})
    except ValueError as e:
        raise ValueError(f"row {index}: {e}") from None


def _frame(raw: Dict[str, Any], index: Any, pandas: Optional[bool]):
    columns = decode_all(raw)
    if pandas is False:
        return columns
    try:
        import pandas as pd
    except ImportError:
        if pandas:
            raise
        return columns
    return pd.DataFrame(columns, index=index)


def takeoff_many(designs: Design, jobs: Optional[int] = None, pandas: Optional[bool] = None):
    """Launch many designs in parallel on the Rust side, with the interpreter released.

    ``designs``: a list (or iterable) of :class:`Params`, a pandas DataFrame whose columns
    are parameter keys (one design per row, e.g. ``e_g_i_g``, ``rho_g_a_g``; an empty cell,
    ``NaN`` or ``None``, keeps the default), or a dict of such columns. ``jobs``: threads (default: every core). Returns the study table's
    columns -- ``status`` (``ok``, ``failed``, ``out_of_regime``, ``invalid``), every output
    of ``tipoff.OUTPUTS`` (for ok rows; ``NaN`` otherwise, as the table leaves them empty),
    ``error`` (why a row is not ok, else ``None``) -- as a pandas DataFrame (indexed as the
    input frame), or as a dict of numpy arrays when pandas is missing or ``pandas=False``.
    Rows are evaluated exactly as a study's points (the same numbers, bit for bit, on any
    number of threads). Ctrl-C stops it once the launches in flight are done.
    """
    params, index = _designs(designs)
    if jobs is not None and (int(jobs) != jobs or jobs < 1):
        raise ValueError(f"`jobs`: expected a number of threads, at least 1, not {jobs!r}")
    cols = _native.takeoff_many([p._native for p in params], jobs)
    return _frame(cols, index, pandas)
