"""Launch parameters: :class:`Params`."""

from __future__ import annotations

import os
from typing import Any, Dict, Mapping

from . import _native

_PRESETS = ("model", "rigid")


def _plain(value: Any) -> Any:
    """A value as the engine reads it: numpy scalars and arrays as Python numbers and lists,
    paths as strings, mappings and sequences element by element."""
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        return value.tolist()
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _curve(value: Any) -> Any:
    """A thrust curve as the engine reads it: a motor file's path (``.eng`` RASP or ``.csv``,
    relative to the working directory), ``{"points": [[t, P], ...]}``, a sequence of
    ``(t, P)`` pairs, or two sequences ``(times, thrusts)`` of equal length."""
    value = _plain(value)
    if value is None or isinstance(value, (str, dict)):
        return value
    if (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(v, list) for v in value)
        and len(value[0]) != 2
        and len(value[0]) == len(value[1])
    ):
        value = [list(p) for p in zip(value[0], value[1])]
    return {"points": value}


def _prepare(changes: Mapping[str, Any]) -> Dict[str, Any]:
    out = {}
    for k, v in changes.items():
        out[k] = _curve(v) if k == "thrust_curve" else _plain(v)
    return out


_RAMP = ("p_max", "t_b")


def _no_ramp_beside_a_curve(changes: Mapping[str, Any], base: Any, native: Any) -> None:
    """Refuse ``p_max``/``t_b`` changed from ``base``'s value (Table 1's for the constructor)
    where the resolved parameters ``native`` launch on a thrust curve: the curve replaces
    the ramp they describe, so the change would be ignored. A parameter file and a study
    refuse them with this message (``tipoff_study::motor``). The value ``base`` holds is no
    change: what :meth:`Params.to_dict` gives reads back."""
    fields = native.to_dict()
    if fields.get("thrust_curve") is None:
        return
    before = base.to_dict()
    for ramp in _RAMP:
        if changes.get(ramp) is not None and fields[ramp] != before[ramp]:
            raise ValueError(
                f"`{ramp}`: `{ramp}` describes the paper's thrust ramp, which `thrust_curve` "
                "replaces: set one or the other"
            )


class Params:
    """One launch's parameters: Table 1 of Chou, Cheng & Huang (2013) unless changed.

    Keywords are the study-file keys, SI units: ``Params(l_g=10.0, d=3.0)``, nested tables as
    dicts or dotted keys (``Params(**{"solver.rtol": 1e-8})``, ``solver={"rtol": 1e-8}``), the
    presets ``model="elastic_elastic" | "rigid_elastic" | "rigid_rigid" | "yao_zhang"`` and
    ``rigid="pseudo" | "true"`` applied first, ``thrust_curve`` a motor file (``.eng``/``.csv``,
    relative to the working directory) or the curve's points (``[(t, P), ...]`` or
    ``(times, thrusts)``). ``None`` leaves a parameter at its default. A designer's inputs
    work as in a study file: ``m_v`` (kg) for ``rho_v_a_v = m_v / l_v``, and degrees for the
    angles (``theta_e_deg``, ``heading_deg``, ``regime={"max_abs_theta_deg": 10}``), never
    both spellings at once; every key is listed in docs/PARAMETERS.md (``sweep params``).

    Invalid values raise ``ValueError`` naming the key, the value and the rule, with the
    message a parameter file gets from ``sweep launch`` (``p_max`` or ``t_b`` changed where the
    launch is on a thrust curve too: the curve replaces the ramp they describe). Instances are immutable, compare
    equal field by field, pickle, and read every parameter as an attribute (``p.l_g``,
    ``p.solver["rtol"]``); the resolved optional ones (``d_r``, ``j``, ``zeta_f``), the masses
    and the ratios are in :attr:`derived`.
    """

    __slots__ = ("_native", "_dict")

    def __init__(self, **params: Any) -> None:
        native = _native.resolve(_prepare(params), None, os.getcwd())
        _no_ramp_beside_a_curve(params, _native.resolve({}, None, os.getcwd()), native)
        object.__setattr__(self, "_native", native)
        object.__setattr__(self, "_dict", None)

    @classmethod
    def _wrap(cls, native: Any) -> "Params":
        p = cls.__new__(cls)
        object.__setattr__(p, "_native", native)
        object.__setattr__(p, "_dict", None)
        return p

    @classmethod
    def case1(cls) -> "Params":
        """The paper's Case 1: rigid vehicle on a rigid guideway (R.R., pseudo-rigid EI)."""
        return cls._wrap(_native.case(1))

    @classmethod
    def case2(cls) -> "Params":
        """The paper's Case 2: rigid vehicle on an elastic guideway (R.E.)."""
        return cls._wrap(_native.case(2))

    @classmethod
    def case3(cls) -> "Params":
        """The paper's Case 3: elastic vehicle on an elastic guideway (E.E.), Table 1."""
        return cls._wrap(_native.case(3))

    @classmethod
    def from_dict(cls, params: Mapping[str, Any]) -> "Params":
        """Parameters from a mapping of study-file keys (what :meth:`to_dict` gives, or any
        part of it): ``Params.from_dict(p.to_dict()) == p``. Unlike the constructor it takes
        any ``p_max`` and ``t_b`` beside a thrust curve, as :meth:`to_dict` gives them."""
        return cls._wrap(_native.resolve(_prepare(dict(params)), None, os.getcwd()))

    def replace(self, **changes: Any) -> "Params":
        """A copy with ``changes`` applied over these parameters (the same keywords as the
        constructor; a preset applies to these parameters, then the other keys)."""
        native = _native.resolve(_prepare(changes), self._native, os.getcwd())
        _no_ramp_beside_a_curve(changes, self._native, native)
        return Params._wrap(native)

    def to_dict(self) -> Dict[str, Any]:
        """Every parameter by its study-file key (``solver`` and ``regime`` as nested dicts,
        ``None`` for an unset optional one, the thrust curve as ``{"points": [...]}``)."""
        return self._native.to_dict()

    @property
    def derived(self) -> Dict[str, float]:
        """The derived quantities a study records: resolved ``d_r``, ``j``, ``zeta_f``, the
        masses ``m_v``, ``m_g``, ``mass_ratio`` and ``rigidity_ratio``."""
        return self._native.derived()

    def _fields(self) -> Dict[str, Any]:
        if self._dict is None:
            object.__setattr__(self, "_dict", self._native.to_dict())
        return self._dict

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        fields = self._fields()
        if name in fields:
            return fields[name]
        raise AttributeError(f"Params has no parameter `{name}`")

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Params is immutable: use p.replace(%s=...)" % name)

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self._fields()))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Params):
            return NotImplemented
        return self._native.same(other._native)

    __hash__ = None  # type: ignore[assignment]

    def __reduce__(self):
        return (Params.from_dict, (self.to_dict(),))

    def __repr__(self) -> str:
        default = _native.resolve({}, None, os.getcwd()).to_dict()
        changed = {k: v for k, v in self._fields().items() if default.get(k) != v}
        inner = ", ".join(f"{k}={v!r}" for k, v in changed.items())
        return f"Params({inner})"
