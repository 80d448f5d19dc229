"""Exudyn's implicit solver as the biped uses it: its settings per joint variant, a way to keep
its console messages quiet, and the step counts a run reports beside Exudyn's own counters."""
from __future__ import annotations

import contextlib
from dataclasses import dataclass

import exudyn as exu

from .parameters import ModelParameters


def solver_settings(params: ModelParameters) -> exu.SimulationSettings:
    """Exudyn settings for a variant: dense full-pivot LU for the redundant joints, sparse otherwise."""
    sp = params.solver
    s = exu.SimulationSettings()
    s.solution.file.write = False
    s.solution.sensors.active = False
    s.timeIntegration.verboseMode = 0
    s.timeIntegration.numberOfSteps = 1
    s.timeIntegration.endTime = sp.step_size
    s.timeIntegration.newton.relativeTolerance = sp.newton_relative_tolerance
    s.timeIntegration.newton.absoluteTolerance = sp.newton_absolute_tolerance
    s.timeIntegration.generalizedAlpha.spectralRadius = sp.spectral_radius
    s.timeIntegration.newton.useModifiedNewton = True
    s.timeIntegration.newton.maxIterations = sp.newton_max_iterations
    if sp.variant == "redundant":
        s.linearSolver.solverType = exu.LinearSolverType.EigenDense
        s.linearSolver.ignoreSingularJacobian = True
    else:
        s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        s.linearSolver.reuseAnalyzedPattern = True
    return s


@contextlib.contextmanager
def quiet():
    """Keep Exudyn's console messages (Newton warnings, step reductions) out of the user's terminal.

    :meth:`BipedSimulation.advance_to` silences Exudyn by itself; a loop of many short steps can
    wrap itself in this once, which saves the switching at every step."""
    before = exu.config.printToConsole
    exu.config.printToConsole = False
    try:
        yield
    finally:
        exu.config.printToConsole = before


@dataclass
class StepCounts:
    """What a run counts over all its ``SolveSteps`` calls (Exudyn counts per call)."""

    steps: int = 0    #: accepted solver steps
    nominal: int = 0  #: steps the calls would take without any step cut
    retries: int = 0  #: communication steps solved again without the contacts' step cuts

    def statistics(self, it) -> dict[str, int]:
        """Counts since the start, with Exudyn's iteration counters ``it`` (``solver.it``): accepted
        steps, Newton iterations, Jacobians (each one a factorization), steps beyond the nominal
        ``time / step_size`` (the step cuts after a failed Newton or at a contact's recommended step
        size), discontinuous iterations, switches to full Newton; ``rejected_steps`` is Exudyn's
        error-controlled step counter (0 for this solver); ``contact_retries``: communication steps
        solved again without the contacts' recommended step sizes after Exudyn refused them."""
        return {"steps": self.steps, "newton_iterations": int(it.newtonStepsCount),
                "jacobians": int(it.newtonJacobiCount),
                "rejected_steps": int(it.rejectedAutomaticStepSizeSteps),
                "cut_steps": max(self.steps - self.nominal, 0),
                "discontinuous_iterations": int(it.discontinuousIterationsCount),
                "full_newton_switches": int(it.rejectedModifiedNewtonSteps),
                "contact_retries": self.retries}
