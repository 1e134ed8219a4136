"""The task interface: references, observation, reward, termination and metrics of one control problem.

A task has two halves:

* **per-episode sampling** (:meth:`Task.sample`, :meth:`Task.init_progress`), scalar Python run once per
  reset from the environment's RNG - the single and the vector environment call the same code for each
  vehicle, so a sub-environment of the vector env and a single env seeded alike draw the same episode;
* **per-step evaluation** (:meth:`Task.evaluate`), written against :mod:`auv_env.ops`, so the same code
  runs on floats (one vehicle) and on ``(N,)`` arrays (N vehicles).

A task's reference (``ref``) is a dict of floats and of per-episode tables (tuples of floats in the
single env, ``(N, K)`` arrays in the vector env; read them with ``ops.take``). Its progress (``prog``) is
a dict of floats/ints carried from step to step.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from auv_env.ops import wrap_angle
from auv_env.validation import check_positive, check_range  # noqa: F401 - re-exported for the tasks


class TaskStep(NamedTuple):
    """What :meth:`Task.evaluate` returns for one step (components: floats or arrays)."""

    observation: list[Any]   # task-specific observation components (already scaled)
    reward: Any              # task reward, before the action cost and terminal bonus/penalty
    success: Any             # bool: the task's goal is reached now
    failure: Any             # bool: a task-specific failure (e.g. lost the path)
    errors: tuple[Any, ...]  # tracking errors, in ``error_names`` order, for RMS metrics
    progress: dict[str, Any]


@dataclass(frozen=True)
class ObservationSpec:
    """Name, meaning, unit and bound of one observation component (for docs and the Box space)."""

    name: str
    meaning: str
    scale: str
    bound: float


class Task:
    """Base class; concrete tasks live in this package."""

    #: Short identifier.
    name: str = ""
    #: Observation components this task appends after the common ones.
    observation_spec: tuple[ObservationSpec, ...] = ()
    #: Tracking errors reported as ``rms_<name>`` episode metrics.
    error_names: tuple[str, ...] = ()
    #: The episode metric (lower is better) on which two controllers are compared on this task, e.g. by a study's
    #: probability of improvement; ``None``: ``rms_<first error name>``. An episode without a value (the
    #: ``time_to_goal`` of one that never reached the goal) counts as the worst.
    comparison_metric: str | None = None
    #: Whether reaching the goal ends the episode (``terminated``).
    success_terminates: bool = True
    #: Added to the reward on the step the goal is reached.
    success_bonus: float = 10.0
    #: Subtracted from the reward on a failure (broaching, leaving the depth range, task failure).
    failure_penalty: float = 10.0
    #: Keys of ``ref`` holding per-episode tables (fixed length ``table_length``).
    table_keys: tuple[str, ...] = ()

    @property
    def table_length(self) -> int:
        """Length of each reference table."""
        return 0

    def sample(self, rng: np.random.Generator) -> tuple[tuple[float, ...], dict[str, Any]]:
        """Initial state (8 floats) and the episode's reference (floats and tuples), drawn from ``rng``."""
        raise NotImplementedError

    def init_progress(self, ref: Mapping[str, Any], state: Sequence[float]) -> dict[str, Any]:
        """Progress at the start of the episode (scalar)."""
        return {}

    def evaluate(self, ops: Any, ref: Mapping[str, Any], prog: Mapping[str, Any], s: Sequence[Any],
                 t: Any) -> TaskStep:
        """Observation, reward, success/failure, errors and new progress after a step (generic)."""
        raise NotImplementedError

    def episode_success(self, ops: Any, reached: Any, failed: Any, rms_errors: Mapping[str, Any]) -> Any:
        """Success flag reported at the end of an episode (default: the goal was reached, no failure)."""
        return reached & (failed == False)  # noqa: E712 - works on Python bools and numpy arrays

    def comparison_metric_name(self) -> str:
        """The episode metric that compares controllers on this task (:attr:`comparison_metric`)."""
        if self.comparison_metric:
            return self.comparison_metric
        if not self.error_names:
            raise ValueError(f"task {self.name!r} has neither a comparison_metric nor error_names to compare on")
        return f"rms_{self.error_names[0]}"

    def describe(self) -> dict[str, Any]:
        """The task's parameters as a plain dict."""
        return {k: v for k, v in vars(self).items() if not k.startswith("_") and k != "observation_spec"}

    # -- control-relevant definition (model-predictive controllers) -------------------------------------------
    #: Default weights of the task's control cost (see :meth:`control_residuals`); ``None``: the task defines no
    #: control cost, and a model-predictive controller refuses it at construction.
    control_weights: Mapping[str, float] | None = None
    #: Gauss-Newton iterations per control step a real-time NMPC takes on this task's cost (1: the classic real-time
    #: iteration, one QP a step). A task whose iteration contracts slowly, so that one QP a step leaves the plan
    #: measurably short of the optimum, asks for more (measured by ``benchmarks/mpc_speed.py``).
    control_iterations: int = 1
    #: Names of the entries of one stage of the control reference (see :meth:`control_reference`).
    control_reference_names: tuple[str, ...] = ()

    def control_reference(self, ops: Any, ref: Mapping[str, Any], progress: dict[str, Any], state: Sequence[float],
                          t: float, horizon: int, dt: float, weights: Mapping[str, float]) -> list[list[Any]]:
        """The control reference at the ``horizon + 1`` prediction stages ``t, t + dt, ...`` (one vehicle).

        ``progress`` is the controller's own progress along the task (start it with :meth:`init_progress`); it is
        updated in place with the same rules as :meth:`evaluate`. Angles come unwrapped next to ``state``'s heading.
        Returns ``horizon + 1`` rows of ``len(control_reference_names)`` entries.
        """
        raise NotImplementedError(f"task {self.name!r} defines no control reference")

    def control_residuals(self, ops: Any, x: Sequence[Any], u: Sequence[Any], ref_k: Sequence[Any],
                          weights: Mapping[str, float]) -> list[Any]:
        """Weighted residuals of one prediction stage: the task's stage cost is their sum of squares.

        ``x`` is the state ``[x, y, z, psi, u, v, w, r]`` (components), ``u`` the normalised wrench and ``ref_k``
        one row of :meth:`control_reference`. Written on backend ops (CasADi for the MPC's model, floats to score
        a closed loop), so the controller's cost and its evaluation are the same code.
        """
        raise NotImplementedError(f"task {self.name!r} defines no control residuals")


def false_like(ops: Any, like: Any) -> Any:
    """``False`` as a Python bool or an array of the shape of ``like`` (for tasks with no such event)."""
    return ops.zeros_like(like) != 0.0


def body_frame_error(ops: Any, dx: Any, dy: Any, psi: Any) -> tuple[Any, Any]:
    """An NED horizontal vector (dx, dy) expressed in the body frame of heading ``psi``."""
    c, s = ops.cos(psi), ops.sin(psi)
    return c * dx + s * dy, c * dy - s * dx


def heading_residuals(ops: Any, error: Any, weight: float) -> list[Any]:
    """``(1 - cos e, sin e)`` times ``weight``: squares sum to ``2 weight^2 (1 - cos e)``, smooth and periodic."""
    return [weight * (1.0 - ops.cos(error)), weight * ops.sin(error)]


def soft_position_scale(ops: Any, squared_distance: Any, weight: float, huber: float) -> Any:
    """Scale of position residuals: ``weight / (1 + q / huber^2)^(1/4)``, ``q`` the squared distance.

    The cost then grows linearly beyond ``huber`` m, so a distant goal does not swamp the other terms.
    """
    return weight / ops.sqrt(ops.sqrt(1.0 + squared_distance / (huber * huber)))


def unwrap_near(angle: float, near: float) -> float:
    """``angle`` shifted by a multiple of 2 pi to lie within pi of ``near``."""
    return near + wrap_angle(angle - near)
