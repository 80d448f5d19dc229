"""How a run ends: the status strings every summary, table and FMU output uses.

A module of its own, with no Exudyn behind it, so the report and the studies' tables can compare
statuses without loading the simulation."""
from __future__ import annotations

#: a simulation's endings: walked to the end, fell (:class:`~.parameters.FallCriteria`), or Exudyn
#: could not solve a step
OK, FELL, SOLVER_FAILED = "ok", "fell", "solver-failed"
#: not a simulation's ending: what is recorded for a trial or a study's job that raised instead
ERROR = "error"
