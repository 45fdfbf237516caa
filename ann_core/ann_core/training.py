"""Running a case's tasks on a network: training and testing.

Error measure (printed and compared with `error_threshold`): the total squared error of
a pass over the task's rows, E = sum_rows sum_outputs (target - actual)^2.  Training by
backpropagation stops at the epoch limit or as soon as an epoch ends with E below the
threshold.  Each epoch sums the errors it sees on the way (each row just before its step);
only when that running sum is below the threshold is the network re-measured with
learning off, and training stops if that E is below too.  So the check costs nothing
until training is nearly done, and the reported E is the one a testing task would see.
A testing task runs every row with learning off and passes when its E is within its
threshold.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ann_core.backends import LocalBackend
from ann_core.case import Case, Task
from ann_core.evolution import evolve
from ann_core.network import Ann

HISTORY_POINTS = 200         # points kept of a training task's error curve

# progress(task, epoch, error) is called now and then during training.
Progress = Callable[[Task, int, float], None]


@dataclass(frozen=True)
class TaskResult:
    task: Task
    error: float
    epochs: int                        # epochs run (0 for testing)
    passed: bool                       # error <= threshold
    actual: np.ndarray | None = None   # (rows, outputs): testing only
    history: tuple[tuple[int, float], ...] = ()   # (epoch, total error seen), backprop training
    evolution: object | None = None    # training-evolution/-reinforce: its EvolutionState (ann_core/evolution.py)

    def advice(self) -> str:
        """What to try when a training task ended above its threshold."""
        if self.passed or not self.task.training:
            return ""
        return (f"training stopped at the epoch limit ({self.epochs}) with total error "
                f"{self.error:.6g}, above the threshold {self.task.error_threshold:g}; try "
                f"another --seed, more epochs, or a different learning_rate")


def train_backprop(net: Ann, task: Task, progress: Progress | None = None,
                   every: int = 50) -> TaskResult:
    err = float("inf")
    # The error curve, at most HISTORY_POINTS points: every `stride`-th epoch and the last.
    stride = max(1, task.epochs // HISTORY_POINTS)
    history = []
    for epoch in range(1, task.epochs + 1):
        err = net.train_epoch(task.inputs, task.outputs)
        if err < task.error_threshold:
            err = total_error(net, task)[0]
            if err < task.error_threshold:
                break
        if epoch % stride == 0 or epoch == 1:
            history.append((epoch, err))
        if progress is not None and epoch % every == 0:
            progress(task, epoch, err)
    if progress is not None:
        progress(task, epoch, err)
    if not history or history[-1][0] != epoch:
        history.append((epoch, err))
    return TaskResult(task=task, error=err, epochs=epoch, passed=err < task.error_threshold, history=tuple(history))


def train_hebbian(net: Ann, task: Task, progress: Progress | None = None) -> TaskResult:
    for epoch in range(1, task.epochs + 1):
        for x in task.inputs:
            net.hebbian_step(x)
        if progress is not None and (epoch % 50 == 0 or epoch == task.epochs):
            progress(task, epoch, float("nan"))
    # Unsupervised: with output rows the error is reported, without them there is none.
    if task.outputs is None:
        return TaskResult(task=task, error=float("nan"), epochs=task.epochs, passed=True)
    err = total_error(net, task)[0]
    return TaskResult(task=task, error=err, epochs=task.epochs,
                      passed=err <= task.error_threshold)


def total_error(net: Ann, task: Task) -> tuple[float, np.ndarray]:
    net.reset()
    actual = np.vstack([net.run(x) for x in task.inputs])
    return float(np.sum((task.outputs - actual) ** 2)), actual


def test(net: Ann, task: Task) -> TaskResult:
    err, actual = total_error(net, task)
    return TaskResult(task=task, error=err, epochs=0, passed=err <= task.error_threshold,
                      actual=actual)


def train_evolution(net: Ann, task: Task, backend=None, **hooks) -> TaskResult:
    """CMA-ES or REINFORCE on the task's fitness (ann_core/evolution.py), on `backend` (default: this
    process); `hooks` go to `evolve` (saving after each generation, progress)."""
    state = evolve(net, task, backend or LocalBackend(1), **hooks)
    return TaskResult(task=task, error=float("nan"), epochs=len(state.fitness), passed=True, evolution=state)


def run_case(net: Ann, case: Case, progress: Progress | None = None,
             testing_only: bool = False, evolution=None) -> list[TaskResult]:
    """`evolution(net, task) -> TaskResult` runs a training-evolution or -reinforce task (default:
    `train_evolution` in this process)."""
    results = []
    for task in case.tasks:
        if task.mode == "testing":
            results.append(test(net, task))
        elif testing_only:
            continue
        elif task.evolution is not None:             # training-evolution, training-reinforce
            results.append((evolution or train_evolution)(net, task))
        elif task.mode == "training-backpropagation":
            results.append(train_backprop(net, task, progress))
        else:
            results.append(train_hebbian(net, task, progress))
    return results
