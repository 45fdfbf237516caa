"""Benchmark: the simulator's speed as a real-time factor, with ir-sim as a peer.

Measured in one run, each on the packaged default world with the robot driving:
  world, IR only        8 IR ray casts + physics per control step (what ir-sim does too)
  world, IR + camera    the same plus the 52-column camera image
  node                  EpuckSimNode stepping and publishing every topic, nobody listening
  ir-sim                one differential-drive robot, an 8-beam 2-D lidar of the IR range,
                        the same arena and blocks, the same 64 ms step
Real-time factor = sim time / wall time.  And the two engines of the sensors side by side
(epuck_sim_node/compiled.py against pymunk's and numpy's rays):
  fast_path             one frame of the fast path (world step, IR, camera, the full
                        controller) on either engine: the median of 5 rounds taken in turns
                        (reference, compiled, reference, ...), every round kept
  blocks                a frame's cost (world step, IR, camera) on the compiled engine
                        against the number of blocks, at the default world's density
  robots                a frame's cost (every robot's sensors, its command, the step) of
                        one 3 m world against the number of robots in it
  batched               EpuckSeek-v0's steps per second: N = 64 worlds batched
                        (gymnasium.make_vec) against the single env on the reference
                        engine, one process (one core) each, 5 rounds in turns
Run with `make bench`.
"""
from __future__ import annotations

import math
import tempfile
import time
from pathlib import Path

from epuck_common.ros_env import keep_dds_local, private_domain

keep_dds_local(private_domain())

import statistics  # noqa: E402

import numpy as np  # noqa: E402

from epuck_common import epuck  # noqa: E402
from epuck_eval import controllers  # noqa: E402
from epuck_eval.episode import command_of  # noqa: E402
from epuck_sim_node.simulation import Simulation  # noqa: E402
from epuck_sim_node.world import ENGINES, SimSettings, World  # noqa: E402
from epuck_sim_node.world_config import parse_world  # noqa: E402
from safeio.yamlfile import parse_yaml  # noqa: E402
from epuck_sim_node.world_config import load_world  # noqa: E402

import results  # noqa: E402

STEPS = 1500


def rtf_of(loops: dict, rounds: int = 5, steps: int = STEPS, period: float = epuck.CONTROL_PERIOD) -> dict:
    """Best real-time factor of each loop over `rounds` rounds, the loops taking turns within
    a round: on a shared machine a burst of other work then slows one round of every loop,
    not every round of one."""
    best = {name: float("inf") for name in loops}
    for _ in range(rounds):
        for name, fn in loops.items():
            t0 = time.perf_counter()
            fn(steps)
            best[name] = min(best[name], time.perf_counter() - t0)
    return {name: steps * period / wall for name, wall in best.items()}


def world_loop(camera: bool):
    def run(steps):
        w = World(load_world(), seed=0)
        for k in range(steps):
            raw = w.read_ir().raw
            if camera:
                w.camera_image()
            turn = 3.0 if raw[[0, 1, 6, 7]].max() > 150 else 0.0
            w.set_wheel_speeds(5.0 + turn, 5.0 - turn)
            w.step()
    return run


def fast_path_loop(engine: str):
    def run(steps):
        sim, controller = Simulation(load_world(), 0, SimSettings(engine=engine)), controllers.make("ann")
        for _ in range(steps):
            sim.command(*command_of(controller, sim.frame()))
            sim.step()
    return run


def rounds_us(loops: dict, rounds: int = 5, steps: int = STEPS) -> dict:
    """us per step of each loop in every round, the loops taking turns within a round."""
    out = {name: [] for name in loops}
    for _ in range(rounds):
        for name, fn in loops.items():
            t0 = time.perf_counter()
            fn(steps)
            out[name].append((time.perf_counter() - t0) / steps * 1e6)
    return out


def blocks_world(n: int):
    """n blocks at random at the default world's density (6 blocks a square metre)."""
    side = max(1.0, round((n / 6) ** 0.5, 2))
    text = f"arena: {{width: {side}, height: {side}}}\nrandom: {{blocks: {n}, seed: 1}}\n"
    return parse_world(parse_yaml(text, f"blocks-{n}.yml"))


def frame_us_by_blocks(counts=(4, 16, 64, 200, 500), steps: int = 300, engine: str = "compiled") -> dict:
    out = {}
    for n in counts:
        w = World(blocks_world(n), 0, SimSettings(engine=engine))
        w.set_wheel_speeds(3.0, 3.5)
        w.read_ir(), w.camera_image(), w.step()           # loaded and warm
        t0 = time.perf_counter()
        for _ in range(steps):
            w.read_ir()
            w.camera_image()
            w.step()
        out[str(n)] = round((time.perf_counter() - t0) / steps * 1e6, 1)
    return out


ROBOT_COLORS = ("green", "red", "blue", "yellow", "cyan", "magenta")


def robots_world(n: int, side: float = 3.0):
    """n robots on a grid in a side x side arena, each seeking one of six coloured blocks."""
    cols = math.ceil(n ** 0.5)
    gap = side / (cols + 1)
    robots = "\n".join(f"  - {{name: r{k}, pose: [{-side / 2 + gap * (1 + k % cols):.3f}, "
                       f"{-side / 2 + gap * (1 + k // cols):.3f}, {0.3 * k:.2f}], target: t{k % 6}}}" for k in range(n))
    blocks = "\n".join(f"  - {{name: t{j}, pose: [{-1.2 + 0.48 * j:.2f}, {side / 2 - 0.1}, 0], size: [0.05, 0.05], "
                       f"color: {c}}}" for j, c in enumerate(ROBOT_COLORS))
    text = f"arena: {{width: {side}, height: {side}}}\nblocks:\n{blocks}\nrobots:\n{robots}\n"
    return parse_world(parse_yaml(text, f"robots-{n}.yml"))


def frame_us_by_robots(counts=(1, 4, 8, 16, 32), steps: int = 100) -> dict:
    """us per frame of a world with n robots: every robot's frame, its command, the step."""
    out = {}
    for n in counts:
        sim = Simulation(robots_world(n), 0)
        for rep in range(steps + 1):
            if rep == 1:
                t0 = time.perf_counter()
            sim.frames()
            for i in range(n):
                sim.command(0.1, 0.5, robot=i)
            sim.step()
        out[str(n)] = round((time.perf_counter() - t0) / steps * 1e6, 1)
    return out


def env_steps_per_s(env, steps: int, n: int = 1) -> float:
    """Environment steps a second (n worlds a call) over `steps` calls of random actions."""
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    shape = (n, 2) if n > 1 else (2,)
    actions = rng.uniform(-epuck.MAX_WHEEL_SPEED, epuck.MAX_WHEEL_SPEED, (steps,) + shape).astype(np.float32)
    t0 = time.perf_counter()
    for a in actions:
        env.step(a)
    return steps * n / (time.perf_counter() - t0)


def batched(n: int = 64, rounds: int = 5) -> dict:
    import gymnasium as gym
    import epuck_gym  # noqa: F401  (registers EpuckSeek-v0)
    single = gym.make("EpuckSeek-v0", engine="reference")
    vector = gym.make_vec("EpuckSeek-v0", num_envs=n)
    env_steps_per_s(single, 20), env_steps_per_s(vector, 3, n)              # loaded and warm
    ref, bat = [], []
    for _ in range(rounds):
        ref.append(env_steps_per_s(single, 1000))
        bat.append(env_steps_per_s(vector, 1000 // n + 1, n))
    ratios = [b / r for b, r in zip(bat, ref)]
    return {"n": n, "steps_per_s_per_core": round(statistics.median(bat)),
            "reference_steps_per_s": round(statistics.median(ref)),
            "ratio_to_reference": round(statistics.median(ratios), 3),
            "rounds": {"batched": [round(x) for x in bat], "reference": [round(x) for x in ref]}}


def engines() -> dict:
    per_round = rounds_us({e: fast_path_loop(e) for e in ENGINES})
    ref, com = (statistics.median(per_round[e]) for e in ENGINES)
    blocks = frame_us_by_blocks((4, 16, 64, 200, 500, 1000))
    blocks_reference = frame_us_by_blocks(engine="reference")
    robots, vector = frame_us_by_robots(), batched()
    print(f"fast path, one frame: reference {ref:.0f} us, compiled {com:.0f} us ({ref / com:.2f}x; medians of "
          f"5 rounds in turns)")
    print("frame (step, IR, camera) by blocks, compiled: " + ", ".join(f"{n}: {us:.0f} us" for n, us in blocks.items())
          + f" (200 / 16: {blocks['200'] / blocks['16']:.2f}x); reference: "
          + ", ".join(f"{n}: {us:.0f} us" for n, us in blocks_reference.items()))
    print("frame (every robot's sensors and command, the step) by robots: "
          + ", ".join(f"{n}: {us:.0f} us ({epuck.CONTROL_PERIOD * 1e6 / us:.0f}x real time)" for n, us in robots.items()))
    print(f"EpuckSeek-v0: batched N = {vector['n']}: {vector['steps_per_s_per_core']} steps/s on one core, reference "
          f"single env {vector['reference_steps_per_s']} steps/s ({vector['ratio_to_reference']:.2f}x; median of 5 "
          f"rounds in turns)")
    return {"fast_path": {"reference_frame_us": round(ref, 1), "compiled_frame_us": round(com, 1),
                          "speedup": round(ref / com, 3), "rounds_us": per_round},
            "blocks": blocks, "blocks_reference": blocks_reference,
            "blocks_200_to_16": round(blocks["200"] / blocks["16"], 3),
            "robots": {n: {"frame_us": us, "real_time_factor": round(epuck.CONTROL_PERIOD * 1e6 / us, 1)}
                       for n, us in robots.items()},
            "batched": vector}


def node_loop(steps):
    import rclpy
    from rclpy.context import Context
    from rclpy.parameter import Parameter

    from epuck_sim_node.sim_node import EpuckSimNode
    ctx = Context()
    rclpy.init(context=ctx)
    node = EpuckSimNode(context=ctx, parameter_overrides=[Parameter("real_time_factor", value=0.0),
                                                          Parameter("free_run", value=True)])
    try:
        for _ in range(steps):
            node.sim.command(0.1, 0.4)                   # a command for every frame, as a controller sends
            node.tick()
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)


IRSIM_WORLD = """
world: {{height: {h}, width: {w}, step_time: 0.064, sample_time: 0.064, collision_mode: 'stop'}}
robot:
  - kinematics: {{name: 'diff'}}
    shape: {{name: 'circle', radius: 0.037}}
    state: [{rx}, {ry}, {rth}]
    goal: [{gx}, {gy}, 0]
    behavior: {{name: 'dash'}}
    vel_max: [0.126, 4.8]
    sensors:
      - {{name: 'lidar2d', range_min: 0, range_max: 0.07, angle_range: 6.283, number: 8}}
obstacle:
{blocks}
"""


def irsim_loop():
    try:
        import irsim
    except ImportError:
        return None
    cfg = load_world()
    ox, oy = cfg.arena_width / 2, cfg.arena_height / 2       # ir-sim's origin is a corner
    blocks = "\n".join(f"  - {{shape: {{name: 'rectangle', length: {b.sx}, width: {b.sy}}}, "
                       f"state: [{b.x + ox}, {b.y + oy}, {b.theta}]}}" for b in cfg.blocks)
    goal = cfg.block(cfg.target)
    text = IRSIM_WORLD.format(h=cfg.arena_height, w=cfg.arena_width, rx=cfg.robot_pose[0] + ox,
                              ry=cfg.robot_pose[1] + oy, rth=cfg.robot_pose[2], gx=goal.x + ox,
                              gy=goal.y + oy, blocks=blocks)
    folder = Path(tempfile.mkdtemp())
    (folder / "epuck_arena.yaml").write_text(text)

    def run(steps):
        env = irsim.make(str(folder / "epuck_arena.yaml"), display=False, disable_all_plot=True,
                         headless=True, log_level="WARNING")
        for _ in range(steps):
            env.step()
            env.robot_list[0].get_lidar_scan()
        env.end(0) if hasattr(env, "end") else None
    return run


def main() -> None:
    loops = {"world, IR only": world_loop(camera=False), "world, IR + camera": world_loop(camera=True),
             "node, all topics": node_loop}
    peer = irsim_loop()
    if peer is not None:
        loops["ir-sim 2-D lidar (peer)"] = peer
    results_of = rtf_of(loops)
    print(f"{STEPS} control steps of {epuck.CONTROL_PERIOD * 1e3:.0f} ms, best of 5 rounds taken in turns")
    print(f"{'what':<26} {'real-time factor':>17} {'vs ir-sim':>10}")
    base = results_of.get("ir-sim 2-D lidar (peer)")
    for name, value in results_of.items():
        ratio = f"{value / base:.2f}x" if base else "-"
        print(f"{name:<26} {value:>16.0f}x {ratio:>10}")
    if base is None:
        print("ir-sim is not installed: `pip install ir-sim` to measure the peer")
    results.write("sim", {"steps": STEPS, "real_time_factor": {k: round(v, 1) for k, v in results_of.items()},
                          "node_to_irsim": round(results_of["node, all topics"] / base, 3) if base else None,
                          **engines()})


if __name__ == "__main__":
    main()
