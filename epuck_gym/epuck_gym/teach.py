"""`python -m epuck_gym.teach`: the report's teaching loop, interactive.  The learned
controller drives; when it collides, gets stuck (no progress toward the target for
`--stuck` s) or you press Enter, the run pauses and shows the situation (OUT/pause.png:
the arena from above, the camera, the IR readings; and in the terminal what each network
answered and what the expert would do).  You give the wheel speeds:

    a          accept the expert's answer
    L R        two numbers in -1..1 (fractions of the max wheel speed)
    s          skip (no example)

A bad answer is asked again.  The example (the frame's inputs, your wheels) is appended to
the three networks' case files in OUT, the networks are trained on from where they were for
`--epochs` epochs (seconds), and the run goes on from the paused state with them.
`--teacher expert` answers every pause with the expert (DAgger, for tests and CI).

    python -m epuck_gym.teach --world my_world.yml --out out/teach
    python -m epuck_gym.teach --episodes 6 --seed 3 --teacher expert --out out/teach

`--episodes N --seed S` runs N episodes (in `--world`, or without it in generated training
worlds from world seed S) and writes OUT/teach.json: examples_added, success_before and
success_after (the N episodes without pauses, before and after the teaching), one row per
pause; OUT holds the grown case files and the retrained networks (`--networks DIR`: start
from those instead of the shipped ones).
"""
from __future__ import annotations

import argparse
import json
import select
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ann_core import serialize
from epuck_common import epuck
from epuck_control import learned
from epuck_eval.controllers import LearnedController
from epuck_eval.expert import Expert
from epuck_eval.shortest_path import DistanceField
from epuck_eval.targets import target_color
from epuck_control.color import DEFAULT_COLOR
from epuck_gym.dagger import Data, as_written
from epuck_gym.learn import LearnConfig, read_data, train, write_fusion_case, write_layer_cases
from epuck_gym.worlds import TRAINING_FAMILIES, world_set
from epuck_sim_node import topdown
from epuck_sim_node.simulation import Simulation
from epuck_sim_node.world_config import load_world
from safeio import atomic
from safeio.errors import InputError

TEACHERS = ("human", "expert")


@dataclass(frozen=True)
class TeachConfig:
    budget_s: float = 60.0
    stuck_s: float = 3.0            # s without `progress_m` of progress toward the target: stuck
    progress_m: float = 0.02
    epochs: int = 20                # epochs of training on after each example


@dataclass
class Situation:
    """What a pause shows."""
    time_s: float
    reason: str                     # collision, stuck, key
    ranges: np.ndarray              # (8,) m
    shares: np.ndarray              # (8,) the camera's column shares of the target colour
    avoid: tuple[float, float]      # what each network answered
    seek: tuple[float, float]
    wheels: tuple[float, float]     # the fusion's: what the controller would drive
    expert: tuple[float, float]
    image: np.ndarray | None = None  # (39, 52, 3) the frame's camera image

    def text(self) -> str:
        ir = " ".join("-" if not np.isfinite(r) else f"{r * 100:.1f}" for r in self.ranges)
        cam = " ".join(f"{v:.2f}" for v in self.shares)
        return (f"paused at {self.time_s:.2f} s ({self.reason})\n"
                f"  IR ps0..ps7 (cm): {ir}\n  camera, target's share per column bin (left to right): {cam}\n"
                f"  avoid network: {self.avoid[0]:+.2f} {self.avoid[1]:+.2f}   seek network: "
                f"{self.seek[0]:+.2f} {self.seek[1]:+.2f}   fusion (would drive): {self.wheels[0]:+.2f} "
                f"{self.wheels[1]:+.2f}\n  expert: {self.expert[0]:+.2f} {self.expert[1]:+.2f}")


def parse_answer(text: str, expert: tuple[float, float]) -> tuple[str, tuple[float, float] | None] | None:
    """("accept"|"wheels"|"skip", wheels or None) for an answer; None when it is not one."""
    words = text.strip().lower().split()
    if words in (["a"], ["accept"]):
        return "accept", expert
    if words in (["s"], ["skip"]):
        return "skip", None
    if len(words) == 2:
        try:
            left, right = float(words[0]), float(words[1])
        except ValueError:
            return None
        if all(np.isfinite(v) and -1.0 <= v <= 1.0 for v in (left, right)):
            return "wheels", (left, right)
    return None


class HumanTeacher:
    """Asks on the terminal; the picture of each pause in `picture`."""

    def __init__(self, picture: Path, read=input, write=print) -> None:
        self.picture, self.read, self.write = picture, read, write

    def answer(self, situation: Situation, world) -> tuple[str, tuple[float, float] | None]:
        draw(world, situation, self.picture)
        self.write(situation.text() + f"\n  picture: {self.picture}")
        while True:
            try:
                got = parse_answer(self.read("wheels? [a]ccept the expert, 'L R' in -1..1, [s]kip: "),
                                   situation.expert)
            except EOFError:
                return "skip", None
            if got is not None:
                return got
            self.write("  not an answer: 'a', 's', or two numbers in -1..1 such as '0.5 -0.5'")


class ExpertTeacher:
    def answer(self, situation: Situation, world) -> tuple[str, tuple[float, float] | None]:
        return "accept", situation.expert


def key_pressed() -> bool:
    """Enter pressed on a terminal since the last frame."""
    if not sys.stdin.isatty():
        return False
    ready, _, _ = select.select([sys.stdin], [], [], 0.0)
    if ready:
        sys.stdin.readline()
        return True
    return False


# ---- one episode with pauses -----------------------------------------------------------

class Lesson:
    """The networks being taught and their case files in `folder`."""

    def __init__(self, folder: Path, config: TeachConfig) -> None:
        self.folder, self.config = folder, config
        self.data = read_data(folder)
        self.nets = {name: serialize.load(folder / f"{name}.net.yml") for name in learned.SIZES}
        self.added = 0

    def controller(self, color: str) -> LearnedController:
        return LearnedController(color, networks=self.nets)

    def add(self, ir, cam, wheels) -> None:
        """One example in every case file, then each network trained on from where it was."""
        row = Data(ir=np.array([ir]), cam=np.array([cam]), label=np.array([wheels]))
        self.data = self.data + row.rounded()
        self.added += 1
        width = self.nets["seek"].input.size
        memory = next(k for k, w in learned.SEEK_MEMORIES.items() if w == width)
        config = LearnConfig(epochs=self.config.epochs, memory=memory)
        write_layer_cases(self.folder, self.data, config)
        # trained from the rows in hand (read back or rounded as the case files hold them), without
        # reading 2 MB of YAML back
        for name, inputs in (("avoid", self.data.ir), ("seek", self.data.cam[:, :width])):
            self.nets[name], _ = train(self.folder, name, 0, start=self.nets[name], epochs=self.config.epochs,
                                       rows=(inputs, self.data.label))
        fused = write_fusion_case(self.folder, self.data, self.nets, config)
        self.nets["fusion"], _ = train(self.folder, "fusion", 0, start=self.nets["fusion"], epochs=self.config.epochs,
                                       rows=(as_written(fused), self.data.label))


def run_episode(cfg, seed: int, lesson: Lesson | None, nets: dict, teacher, config: TeachConfig,
                pauses: list | None = None) -> bool:
    """One episode of the learned controller (of `nets`, or of the lesson's as they grow);
    with a lesson and a teacher, paused on a collision, when stuck, or on Enter.  Reached?"""
    sim = Simulation(cfg, seed)
    world = sim.world
    color = target_color(world.config, world.config.robots[0]) or DEFAULT_COLOR
    controller = LearnedController(color, networks=lesson.nets if lesson else nets)
    expert, field = Expert(world), DistanceField(world)
    watch = Progress(field, config)
    for step in range(round(config.budget_s / epuck.CONTROL_PERIOD)):
        frame = sim.frame()
        if frame.target_reached:
            return True
        ir, cam = controller.inputs(frame.ir.range, frame.image)
        label = expert.wheels()
        reason = None
        if lesson is not None:
            reason = watch.reason(world, step)
        if reason is not None:
            a, s = controller.avoid.answer(ir), controller.seek.answer(cam)
            situation = Situation(world.time, reason, np.asarray(frame.ir.range), cam[:learned.BINS], a, s,
                                  controller.fusion.wheels(a, s), label, frame.image)
            what, wheels = teacher.answer(situation, world)
            if wheels is not None:
                lesson.add(ir, cam, wheels)
                controller = _carry_on(controller, lesson, color)
            pauses.append({"episode_seed": seed, "time_s": round(world.time, 3), "reason": reason, "answer": what,
                           "wheels": None if wheels is None else [round(v, 4) for v in wheels],
                           "expert": [round(v, 4) for v in label]})
            watch.restart(world, step)
        left, right = controller.wheels_of(ir, cam)
        sim.command(*epuck.twist_from_wheels(left * epuck.MAX_WHEEL_SPEED, right * epuck.MAX_WHEEL_SPEED))
        sim.step()
    return world.target_reached(0)


def _carry_on(controller: LearnedController, lesson: Lesson, color: str) -> LearnedController:
    """The retrained networks, the run's memory kept (what the camera saw lately, how long
    the target has been lost)."""
    fresh = lesson.controller(color)
    fresh.seek.trace, fresh.seek.lost = controller.seek.trace, controller.seek.lost
    return fresh


class Progress:
    """Collisions and stuck spells of a run: `reason()` is 'collision', 'stuck', 'key' or None."""

    def __init__(self, field: DistanceField, config: TeachConfig) -> None:
        self.field, self.config = field, config
        self.collisions, self.history = 0, []

    def restart(self, world, step: int) -> None:
        self.collisions = world.robots[0].collisions
        self.history = []

    def reason(self, world, step: int) -> str | None:
        robot = world.robots[0]
        if robot.collisions > self.collisions:
            self.collisions = robot.collisions
            return "collision"
        self.history.append(self.field(*robot.pose[:2]))
        window = round(self.config.stuck_s / epuck.CONTROL_PERIOD)
        if len(self.history) > window:
            self.history.pop(0)
            if self.history[0] - self.history[-1] < self.config.progress_m:
                return "stuck"
        return "key" if key_pressed() else None


# ---- the picture of a pause ------------------------------------------------------------

def draw(world, situation: Situation, path: Path) -> Path:
    """The arena from above with the trail, the camera image, the IR readings and the answers."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(9, 4.5), dpi=100)
    top = fig.add_axes([0.02, 0.05, 0.45, 0.88])
    top.imshow(topdown.render(world, px_per_m=300))
    top.set_title(f"{situation.reason} at {situation.time_s:.1f} s")
    top.axis("off")
    cam = fig.add_axes([0.52, 0.55, 0.45, 0.38])
    if situation.image is not None:             # the frame's own (a new one would draw the noise)
        cam.imshow(situation.image, interpolation="nearest")
    cam.set_title("camera")
    cam.axis("off")
    ir = fig.add_axes([0.55, 0.12, 0.42, 0.3])
    near = learned.nearness(np.where(np.isnan(situation.ranges), np.inf, situation.ranges))
    ir.bar([f"ps{i}" for i in range(8)], near, color="tab:orange")
    ir.set_ylim(0, 1)
    ir.set_ylabel("IR nearness")
    ir.set_title(f"expert {situation.expert[0]:+.2f} {situation.expert[1]:+.2f}; controller "
                 f"{situation.wheels[0]:+.2f} {situation.wheels[1]:+.2f}", fontsize=9)
    fig.savefig(path)
    plt.close(fig)
    return path


# ---- the command -------------------------------------------------------------------------

def build_parser() -> argparse.ArgumentParser:
    d = TeachConfig()
    p = argparse.ArgumentParser(prog="python -m epuck_gym.teach", description=__doc__.splitlines()[0])
    p.add_argument("--world", help="a world file (default: generated training worlds)")
    p.add_argument("--episodes", type=int, default=1, metavar="N", help="episodes (default 1)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="world seed of the generated worlds, noise seeds S.. (0)")
    p.add_argument("--out", default="out/teach", help="folder for the grown case files, networks, teach.json")
    p.add_argument("--networks", metavar="DIR", help="start from these networks and case files (default: the shipped ones)")
    p.add_argument("--teacher", choices=TEACHERS, default="human", help="who answers the pauses (default: you)")
    p.add_argument("--budget", type=float, default=d.budget_s, metavar="S", help=f"s an episode ({d.budget_s:g})")
    p.add_argument("--stuck", type=float, default=d.stuck_s, metavar="S",
                   help=f"s without {d.progress_m * 100:g} cm of progress that count as stuck ({d.stuck_s:g})")
    p.add_argument("--epochs", type=int, default=d.epochs, metavar="N", help=f"training on per example ({d.epochs})")
    return p


def check(args) -> TeachConfig:
    if args.episodes < 1:
        raise InputError(f"must be at least 1, got {args.episodes}", file="--episodes")
    for key in ("budget", "stuck"):
        if not 0 < getattr(args, key) <= 600:
            raise InputError(f"must be in (0, 600] s, got {getattr(args, key):g}", file=f"--{key}")
    if not 1 <= args.epochs <= 1000:
        raise InputError(f"must be in 1..1000, got {args.epochs}", file="--epochs")
    if args.world:
        load_world(args.world)                         # a bad file: its one-line error
    source = networks_folder(args)
    for f in network_files():
        if not (source / f).is_file():
            raise InputError(f"no {f} (a folder of make learn's networks and case files)", file=str(source))
    atomic.check_target(str(Path(args.out) / "teach.json"), "--out")
    return TeachConfig(budget_s=args.budget, stuck_s=args.stuck, epochs=args.epochs)


def networks_folder(args) -> Path:
    """Where the lesson starts from: --networks, or the shipped learned networks."""
    return Path(args.networks) if args.networks else Path(learned.learned_path("avoid")).parent


def network_files() -> list[str]:
    """Each network's case file, network file and script."""
    return [f for name in learned.SIZES for f in (f"{name}.yml", f"{name}.net.yml", f"{name}-net.yml")]


def episodes(args) -> list[tuple[object, int]]:
    """(world config, noise seed) of each episode."""
    if args.world:
        return [(load_world(args.world), args.seed + k) for k in range(args.episodes)]
    worlds = world_set(TRAINING_FAMILIES, args.seed + 2000)       # neither learn's nor evaluate's seeds
    return [(worlds.config(k), k) for k in range(args.episodes)]


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        config = check(args)
        runs = episodes(args)
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    source = networks_folder(args)
    for f in network_files():
        if (source / f).resolve() != (out / f).resolve():
            shutil.copyfile(source / f, out / f)
    lesson = Lesson(out, config)
    before = {k: v for k, v in lesson.nets.items()}
    teacher = ExpertTeacher() if args.teacher == "expert" else HumanTeacher(out / "pause.png")
    success_before = [run_episode(cfg, seed, None, before, None, config) for cfg, seed in runs]
    pauses: list = []
    try:
        for k, (cfg, seed) in enumerate(runs):
            reached = run_episode(cfg, seed, lesson, {}, teacher, config, pauses)
            print(f"episode {k}: {'reached' if reached else 'not reached'}; {lesson.added} examples added so far")
    except KeyboardInterrupt:
        print(f"\ninterrupted: {lesson.added} examples added, the case files and networks in {out}", file=sys.stderr)
        return 130
    success_after = [run_episode(cfg, seed, None, lesson.nets, None, config) for cfg, seed in runs]
    doc = {"examples_added": lesson.added, "success_before": sum(success_before) / len(runs),
           "success_after": sum(success_after) / len(runs), "episodes": len(runs), "teacher": args.teacher,
           "pauses": pauses}
    atomic.write_text(out / "teach.json", json.dumps(doc, indent=2) + "\n")
    print(f"{lesson.added} examples added; success {doc['success_before']:.0%} before, {doc['success_after']:.0%} "
          f"after; wrote {out / 'teach.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
