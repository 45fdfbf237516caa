"""DAgger's data (Ross, Gordon and Bagnell 2011): episodes driven by the learner (or, with
probability `beta` each frame, by the expert), every frame labelled with what the expert
(epuck_eval/expert.py) would have done there.  No ROS here.

A frame's row is what each learned layer sees (epuck_control/learned.py) and the label:

    ir (6,)     the front IR sensors' nearness                 (the avoid network's inputs)
    cam (17,)   the target colour's column shares, how long it has been lost, the shares'
                trace (the seek network's, which reads the first 8, 9 or all 17)
    label (2,)  the expert's wheels, -1..1

so the data covers the states the learner itself reaches, its own mistakes included: the
report's loop ("simulated until a situation it did not know how to handle ... a new
training example covering this was added"), automated.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from epuck_common import epuck
from epuck_eval.expert import Expert
from epuck_eval.targets import target_color
from epuck_control import learned
from epuck_control.color import DEFAULT_COLOR
from epuck_sim_node.simulation import Simulation

FIELDS = {"ir": 6, "cam": len(learned.SEEK_INPUTS), "label": 2}


def as_written(values: np.ndarray) -> np.ndarray:
    """`values` (n, k) as a case file holds them (4 decimals) and ann_core reads them back."""
    return np.array([float(f"{v:.4f}") for v in np.ravel(values)]).reshape(np.shape(values))


@dataclass
class Data:
    """Rows of DAgger's data set, as arrays (n, width) of FIELDS."""
    ir: np.ndarray
    cam: np.ndarray
    label: np.ndarray

    @classmethod
    def empty(cls) -> "Data":
        return cls(*(np.zeros((0, w)) for w in FIELDS.values()))

    def __len__(self) -> int:
        return len(self.label)

    def __add__(self, other: "Data") -> "Data":
        return Data(*(np.vstack([getattr(self, f), getattr(other, f)]) for f in FIELDS))

    def rounded(self) -> "Data":
        """As the case files hold the rows, so that data read back from them is the same."""
        return Data(*(as_written(getattr(self, f)) for f in FIELDS))

    def capped(self, n: int, rng: np.random.Generator) -> "Data":
        """At most n rows, a uniform sample of them (in their order) when there are more."""
        if len(self) <= n:
            return self
        keep = np.sort(rng.choice(len(self), n, replace=False))
        return Data(*(getattr(self, f)[keep] for f in FIELDS))


@dataclass(frozen=True)
class Episode:
    steps: int
    reached: bool
    collisions: int
    expert_frames: int         # frames the expert drove
    path_m: float              # the length of the path driven (true poses, frame to frame)


def rollout(cfg, seed: int, controller, budget_s: float, beta: float, rng: np.random.Generator
            ) -> tuple[Data, Episode]:
    """One episode of `controller` (a LearnedController) in world `cfg` with noise seed
    `seed`; each frame the expert drives instead with probability beta.  Its rows and how
    it went."""
    sim = Simulation(cfg, seed)
    world = sim.world
    expert = Expert(world)
    controller.set_target(target_color(world.config, world.config.robots[0]) or DEFAULT_COLOR)
    controller.restart()
    rows: dict[str, list] = {f: [] for f in FIELDS}
    steps, by_expert = round(budget_s / epuck.CONTROL_PERIOD), 0
    reached, path = False, 0.0
    x0, y0, _ = world.robots[0].pose
    for _ in range(steps):
        x, y, _ = world.robots[0].pose
        path, x0, y0 = path + float(np.hypot(x - x0, y - y0)), x, y
        frame = sim.frame()
        if frame.target_reached:
            reached = True
            break
        ir, cam = controller.inputs(frame.ir.range, frame.image)
        label = expert.wheels()
        mine = controller.wheels_of(ir, cam)
        drive = label if rng.random() < beta else mine
        by_expert += drive is label
        for f, v in zip(FIELDS, (ir, cam, label)):
            rows[f].append(v)
        sim.command(*epuck.twist_from_wheels(drive[0] * epuck.MAX_WHEEL_SPEED, drive[1] * epuck.MAX_WHEEL_SPEED))
        sim.step()
    x, y, _ = world.robots[0].pose
    path += float(np.hypot(x - x0, y - y0))
    reached = reached or world.target_reached(0)
    data = Data(*(np.array(rows[f], dtype=float).reshape(-1, w) for f, w in FIELDS.items()))
    return data, Episode(len(data), reached, world.robots[0].collisions, by_expert, path)
