"""tipoff: the launch of an elastic vehicle from an elastic guideway, from Python.

The same engine as the ``sweep`` command line (a Rust extension module): parameters are
checked with the rules and messages of a parameter file, launches give the study table's
numbers bit for bit, studies write the same files. SI units throughout; parameter names are
the study-file keys (``e_v_i_v``, ``l_g``, ``solver.rtol``), output names the table columns
(``theta_deg``, ``theta_dot_deg``, ``status``).

>>> import tipoff
>>> s = tipoff.takeoff(tipoff.Params.case3())
>>> round(s.theta_dot_deg, 3)
-27.836

Entry points: :class:`Params`, :func:`takeoff` (the take-off summary), :func:`simulate` (the
full history, the RocketPy hand-off), :func:`takeoff_many` (many designs in parallel),
:func:`run_study` (a study file, as ``sweep run``). Errors: :class:`OutOfRegime`,
:class:`SolveError`, ``ValueError`` for bad input. Guide: docs/PYTHON.md.
"""

from __future__ import annotations

from ._launch import Launch, Takeoff, simulate, takeoff, takeoff_many
from ._native import VERSION as __version__
from ._native import OutOfRegime, SolveError
from ._params import Params
from ._study import Matrix, StudyResult, run_study

#: Every output of a launch, in the study catalogue's order: the attributes of
#: :class:`Takeoff` and the columns of :func:`takeoff_many` between ``status`` and ``error``.
from ._native import OUTPUTS

OUTPUTS = tuple(OUTPUTS)

__all__ = [
    "Launch",
    "Matrix",
    "OUTPUTS",
    "OutOfRegime",
    "Params",
    "SolveError",
    "StudyResult",
    "Takeoff",
    "run_study",
    "simulate",
    "takeoff",
    "takeoff_many",
]
