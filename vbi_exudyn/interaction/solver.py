"""Implicit time integration of a coupled system: step choice, settings, checked solve.

The coupled vehicle-bridge system is integrated with Exudyn's generalized-alpha
solver; with ``spectral_radius = 1`` it is the trapezoidal rule (Newmark
beta = 1/4, gamma = 1/2), second-order accurate and without numerical damping.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import exudyn as exu

from ..errors import InputError, SolverError, require_positive, require_range

__all__ = [
    "SolverOptions",
    "SolveStats",
    "choose_time_step",
    "check_time_step",
    "make_settings",
    "solve_dynamic",
    "CoarseStepWarning",
]

#: Steps per period of the highest resolved frequency used for the default step.
STEPS_PER_PERIOD = 20
#: Fewer steps than this per period of the highest retained mode -> warning.
WARN_STEPS_PER_PERIOD = 10
#: Fewer steps than this per period -> error (the mode is not represented at all).
MIN_STEPS_PER_PERIOD = 2


class CoarseStepWarning(UserWarning):
    """The time step resolves the highest retained frequency with few steps."""


@dataclass(frozen=True)
class SolverOptions:
    """Settings of the implicit solve.

    Parameters
    ----------
    time_step_s : float, optional
        Fixed time step h (s). ``None`` chooses it with :func:`choose_time_step`.
    spectral_radius : float
        Generalized-alpha spectral radius rho_inf in [0, 1]; 1 = trapezoidal rule.
    max_time_step_s : float
        Upper bound of an automatically chosen step (s).
    newton_relative_tolerance : float
        Relative tolerance of Newton's method (-).
    newton_absolute_tolerance : float, optional
        Absolute tolerance of Newton's method on the residual (N). Default: a
        fraction of the force scale of the problem (the vehicles' weight; 1e-6 for
        road crossings, see :func:`make_settings`), at least 1e-10. A vehicle at
        rest has a residual at round-off level that no relative tolerance can
        reduce. With 1e-6 a road crossing converges in one iteration per step and
        its deflection histories change by about 3e-6 relative against 1e-12
        (H20-44 on the slab, 30 modes).
    modified_newton : bool
        Keep the Jacobian between steps (Exudyn's modified Newton); the fastest
        choice for the nearly linear road-vehicle crossing.
    """

    time_step_s: float | None = None
    spectral_radius: float = 1.0
    max_time_step_s: float = 1.0e-3
    newton_relative_tolerance: float = 1.0e-8
    newton_absolute_tolerance: float | None = None
    modified_newton: bool = True

    def __post_init__(self) -> None:
        if self.time_step_s is not None:
            require_positive("time_step_s", self.time_step_s, "s")
        require_range("spectral_radius", self.spectral_radius, "-", 0.0, 1.0)
        require_positive("max_time_step_s", self.max_time_step_s, "s")


@dataclass
class SolveStats:
    """What a solve did: steps, Newton work and wall time."""

    n_steps: int
    time_step_s: float
    end_time_s: float
    reached_time_s: float
    newton_iterations: int
    jacobian_updates: int
    wall_s: float

    @property
    def newton_per_step(self) -> float:
        """Mean Newton iterations per step."""
        return self.newton_iterations / max(self.n_steps, 1)


def choose_time_step(
    max_frequency_hz: float, *, max_time_step_s: float = 1.0e-3,
    steps_per_period: int = STEPS_PER_PERIOD,
) -> float:
    """Return a time step (s) that resolves ``max_frequency_hz`` with ``steps_per_period``.

    ``max_frequency_hz`` is the highest frequency that matters: the highest
    retained bridge mode and the contact (wheel-hop) frequencies.
    """
    f = require_positive("max_frequency_hz", max_frequency_hz, "Hz")
    return min(max_time_step_s, 1.0 / (steps_per_period * f))


def check_time_step(time_step_s: float, max_frequency_hz: float, what: str) -> None:
    """Raise or warn when ``time_step_s`` is too coarse for ``max_frequency_hz``.

    Fewer than 2 steps per period of the highest retained mode is an error
    (:class:`InputError` naming ``time_step_s``); fewer than 10 is a
    :class:`CoarseStepWarning`.
    """
    h = require_positive("time_step_s", time_step_s, "s")
    if max_frequency_hz <= 0:
        return
    per_period = 1.0 / (h * max_frequency_hz)
    if per_period < MIN_STEPS_PER_PERIOD:
        raise InputError(
            f"time_step_s = {h:g} s is too large for {what} at {max_frequency_hz:.4g} Hz "
            f"({per_period:.2f} steps per period; at most {1.0 / (2 * max_frequency_hz):.3g} s "
            f"allowed, {1.0 / (STEPS_PER_PERIOD * max_frequency_hz):.3g} s recommended); "
            "use a smaller step or retain fewer modes"
        )
    if per_period < WARN_STEPS_PER_PERIOD:
        warnings.warn(
            f"time_step_s = {h:g} s resolves {what} at {max_frequency_hz:.4g} Hz with only "
            f"{per_period:.1f} steps per period (>= {WARN_STEPS_PER_PERIOD} advised)",
            CoarseStepWarning,
            stacklevel=3,
        )


def make_settings(
    time_step_s: float, end_time_s: float, options: SolverOptions | None = None,
    *, sensors_write_period_s: float | None = None, force_scale_n: float = 1.0,
    tolerance_factor: float = 1.0e-12,
) -> exu.SimulationSettings:
    """Return quiet, file-less Exudyn settings for a fixed-step implicit solve.

    Unless ``options`` gives one, the absolute Newton tolerance is
    ``tolerance_factor * force_scale_n`` (N), at least 1e-10.
    """
    opt = options or SolverOptions()
    n_steps = max(1, int(round(end_time_s / time_step_s)))
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.numberOfSteps = n_steps
    ti.endTime = n_steps * time_step_s
    ti.verboseMode = 0
    ti.adaptiveStep = False
    ti.generalizedAlpha.spectralRadius = float(opt.spectral_radius)
    ti.generalizedAlpha.computeInitialAccelerations = True
    ti.newton.useModifiedNewton = bool(opt.modified_newton)
    ti.newton.relativeTolerance = float(opt.newton_relative_tolerance)
    abs_tol = opt.newton_absolute_tolerance
    if abs_tol is None:
        abs_tol = max(1.0e-10, float(tolerance_factor) * abs(float(force_scale_n)))
    ti.newton.absoluteTolerance = float(abs_tol)
    s.solution.file.write = False
    s.solution.sensors.writePeriod = float(sensors_write_period_s or time_step_s) * 0.999
    s.show.statistics = False
    s.show.computationTime = False
    return s


def solve_dynamic(mbs: exu.MainSystem, settings: exu.SimulationSettings,
                  accept_stop: Callable[[], bool] | None = None) -> SolveStats:
    """Run ``SolveDynamic`` and check that it reached its end time.

    Parameters
    ----------
    accept_stop : callable, optional
        Called when the solve ended early without an exception (a pre-step user function
        returned False); if it returns True the early end is accepted and the statistics
        count the steps completed before the refused one (``reached_time_s`` is the end of
        the last completed step, < ``end_time_s``).

    Raises
    ------
    SolverError
        If Exudyn stops before ``settings.timeIntegration.endTime`` (with or
        without raising) and the stop is not accepted, naming the time reached.
    """
    exu.config.printToConsole = False
    end = settings.timeIntegration.endTime
    h = end / settings.timeIntegration.numberOfSteps
    t0 = time.perf_counter()
    try:
        mbs.SolveDynamic(settings, storeSolver=True)
        failed = None
    except Exception as exc:  # exudyn.SolverError and user-function errors
        failed = exc
    wall = time.perf_counter() - t0
    solver = mbs.sys.get("dynamicSolver") if hasattr(mbs, "sys") else None
    reached = float(solver.it.currentTime) if solver is not None else float("nan")
    early = not (reached >= end - 1e-9 * max(1.0, end))
    accepted = failed is None and early and accept_stop is not None and bool(accept_stop())
    if (failed is not None or early) and not accepted:
        msg = f"the time integration stopped at t = {reached:.6g} s of {end:.6g} s"
        if failed is not None:
            msg += f" ({type(failed).__name__}: {failed})"
        raise SolverError(msg) from failed
    # a refusing pre-step function is called with the time of the step it refuses
    done = int(round(reached / h)) - 1 if accepted else 0
    stats = SolveStats(
        n_steps=(done if accepted else int(settings.timeIntegration.numberOfSteps)),
        time_step_s=h,
        end_time_s=end,
        reached_time_s=done * h if accepted else reached,
        newton_iterations=int(solver.it.newtonStepsCount) if solver is not None else -1,
        jacobian_updates=int(solver.it.newtonJacobiCount) if solver is not None else -1,
        wall_s=wall,
    )
    if not math.isfinite(stats.reached_time_s):  # pragma: no cover - defensive
        raise SolverError("the solver state could not be read after the solve")
    return stats
