"""epuck_gym: the EpuckSeek-v0 environment, the distance field its reward follows, and the
fitness providers that evolve the controller's networks (no ROS)."""
import subprocess
import sys
import textwrap

import gymnasium as gym
import numpy as np
import pytest

import epuck_gym  # noqa: F401  (registers EpuckSeek-v0)
from ann_core import serialize


def test_the_environment_vectorises_over_processes():
    envs = gym.make_vec("EpuckSeek-v0", num_envs=2, vectorization_mode="async", observation="report")
    try:
        obs, _ = envs.reset(seed=[1, 2])
        assert obs.shape == (2, 11)
        obs, rewards, term, trunc, _ = envs.step(np.full((2, 2), 3.0, dtype=np.float32))
        assert obs.shape == (2, 11) and rewards.shape == (2,) and np.all(np.isfinite(rewards))
    finally:
        envs.close()


def evolution_case(tmp_path, options="{families: [open-2, facing-wall], budget_s: 20.0}"):
    case = tmp_path / "evolve.yml"
    case.write_text(textwrap.dedent(f"""
        script: avoidance
        tasks:
          - mode: training-evolution
            fitness: epuck-avoid
            options: {options}
            generations: 3
            population: 4
            episodes: 2
            sigma: 0.5
            seed: 4
        """))
    return case


def test_a_few_generations_in_the_simulator_improve_a_fresh_network(tmp_path):
    out = tmp_path / "net.yml"
    p = subprocess.run([sys.executable, "-m", "ann_core", "train", str(evolution_case(tmp_path)), "-o", str(out),
                        "--seed", "3", "-q", "--workers", "2"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    evo = serialize.load(out).meta["evolution"]
    assert evo["generations_done"] == 3 and evo["env_steps"] > 0
    assert evo["best_fitness"] > evo["start_fitness"]
    assert "best fitness" in p.stdout


@pytest.mark.parametrize("options, field, words", [
    ("{families: [nosuch]}", "tasks.0.options.families", "unknown family 'nosuch'"),
    ("{budget_s: -1.0}", "tasks.0.options.budget_s", "positive"),
    ("{avoid_network: /nonexistent.yml}", "tasks.0.options.avoid_network", "nonexistent"),
    ("{speed: 2}", "tasks.0.options", "speed"),
    ("{controllers: [full, sideways]}", "tasks.0.options.controllers", "full, no-reflex"),
    ("{controllers: [full, full]}", "tasks.0.options.controllers", "distinct"),
    ("{near_penalty: -1.0}", "tasks.0.options.near_penalty", "negative"),
    ("{anchor_penalty: -1.0}", "tasks.0.options.anchor_penalty", "0..1e6"),
    ("{anchor_network: /nonexistent.yml}", "tasks.0.options.anchor_network", "nonexistent"),
])
def test_bad_fitness_options_are_one_line_naming_the_field(tmp_path, options, field, words):
    out = tmp_path / "never.yml"
    p = subprocess.run([sys.executable, "-m", "ann_core", "train", str(evolution_case(tmp_path, options)),
                        "-o", str(out)], capture_output=True, text=True)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert field in p.stderr and words in p.stderr and not out.exists()


def test_an_option_on_the_command_line_overrides_the_case(tmp_path):
    p = subprocess.run([sys.executable, "-m", "ann_core", "train", str(evolution_case(tmp_path)), "-o",
                        str(tmp_path / "x.yml"), "--option", "families=[nosuch]"], capture_output=True, text=True)
    assert p.returncode == 2 and "unknown family 'nosuch'" in p.stderr
    p = subprocess.run([sys.executable, "-m", "ann_core", "train", str(evolution_case(tmp_path)), "-o",
                        str(tmp_path / "x.yml"), "--option", "speed=3"], capture_output=True, text=True)
    assert p.returncode == 2 and "--option speed" in p.stderr and "has no option 'speed'" in p.stderr


def test_make_evolves_driver_evolves_both_networks_and_compares_them(tmp_path):
    out = tmp_path / "evolve"
    p = subprocess.run([sys.executable, "-m", "epuck_gym.evolve", str(out), "--generations", "1", "--population", "2",
                        "--candidate-episodes", "2", "--validation", "2", "--workers", "2", "--episodes", "1", "--seeds", "1",
                        "--held-out-seeds", "0"],
                       capture_output=True, text=True, timeout=900, env=dict(__import__("os").environ, MPLBACKEND="Agg"))
    assert p.returncode == 0, p.stderr[-2000:]
    import json
    summary = json.loads((out / "evolve.json").read_text())
    assert set(summary["networks"]) == {"avoidance", "seek"} and summary["env_steps"] > 0
    for name in ("avoidance", "seek"):
        assert (out / f"{name}.png").read_bytes()[:4] == b"\x89PNG"
        evo = serialize.load(out / f"{name}.net.yml").meta["evolution"]
        assert evo["generations_done"] == 1 and evo["population"] == 2 and evo["episodes"] == 2
    # the seek network was evolved with the evolved avoidance network in place
    assert f"--option avoid_network={out / 'avoidance.net.yml'}" in p.stdout
    table = json.loads((out / "comparison.json").read_text())
    assert set(table) == {"full", "no-reflex"}          # the launcher's controller, and without its reflex
    for rows in table.values():
        assert set(rows) == {"report", "evolved", "paired"}
        assert rows["report"]["episodes"] == rows["evolved"]["episodes"] == rows["paired"]["episodes"] == 9
        assert rows["paired"]["success"]["other"] == pytest.approx(rows["evolved"]["success_rate"], abs=1e-4)
        assert rows["paired"]["spl"]["mean"] == pytest.approx(rows["evolved"]["spl"] - rows["report"]["spl"], abs=2e-4)
    assert "episode by episode" in p.stdout and "McNemar" in p.stdout


def test_make_evolve_on_ray_gives_the_networks_of_local_workers(tmp_path):
    runs = {}
    for backend in ("local", "ray"):
        out = tmp_path / backend
        p = subprocess.run([sys.executable, "-m", "epuck_gym.evolve", str(out), "--generations", "1", "--population", "3",
                            "--candidate-episodes", "2", "--validation", "2", "--workers", "2", "--backend", backend,
                            "--no-compare"],
                           capture_output=True, text=True, timeout=900,
                           env=dict(__import__("os").environ, MPLBACKEND="Agg"))
        assert p.returncode == 0, p.stderr[-2000:]
        runs[backend] = {name: serialize.load(out / f"{name}.net.yml") for name in ("avoidance", "seek")}
    for name in ("avoidance", "seek"):
        a, b = runs["local"][name], runs["ray"][name]
        assert a.meta["evolution"]["fitness"] == b.meta["evolution"]["fitness"]
        assert a.meta["evolution"]["validation"] == b.meta["evolution"]["validation"]
        assert all(np.array_equal(a.links[k].W, b.links[k].W) for k in a.links)


def test_compare_only_needs_the_networks_it_compares(tmp_path):
    p = subprocess.run([sys.executable, "-m", "epuck_gym.evolve", str(tmp_path / "empty"), "--compare-only"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert "avoidance.net.yml" in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "empty").exists()


def test_compare_pools_several_held_out_sets_weighted_by_their_episodes(tmp_path):
    import json
    import shutil
    from importlib import resources
    out = tmp_path / "nets"
    out.mkdir()
    folder = resources.files("ann_core").joinpath("networks", "evolved")
    for name in ("avoidance.net.yml", "seek.net.yml"):
        shutil.copyfile(str(folder.joinpath(name)), out / name)
    p = subprocess.run([sys.executable, "-m", "epuck_gym.evolve", str(out), "--compare-only", "--episodes", "1",
                        "--seeds", "1", "--held-out-seeds", "0", "5", "--workers", "2"],
                       capture_output=True, text=True, timeout=600, env=dict(__import__("os").environ, MPLBACKEND="Agg"))
    assert p.returncode == 0, p.stderr[-2000:]
    table = json.loads((out / "comparison.json").read_text())
    for controller, rows in table.items():
        assert rows["paired"]["episodes"] == 18 and rows["paired"]["unpaired"] == 0
        for label in ("report", "evolved"):
            row = rows[label]
            assert set(row["per_set"]) == {"0", "5"} and row["episodes"] == 18
            # the oracle: each set's own evaluate output, 9 episodes each
            sets = [json.loads((out / f"evaluate_{label}_{controller}_seed{s}.json").read_text()) for s in (0, 5)]
            for k in ("success_rate", "spl", "collisions_per_episode"):
                assert row[k] == pytest.approx(sum(r[k] for r in sets) / 2, abs=1e-4)
                assert [row["per_set"][str(s)][k] for s in (0, 5)] == [r[k] for r in sets]
