"""ann_core's training-reinforce mode: REINFORCE with a baseline on the plastic weights
(no simulator: the `rows` fitness, whose expected score has a gradient to check against)."""
import subprocess
import sys

import numpy as np
import pytest

from ann_core import serialize

from helpers import INPUT, OR, evolve_case, on_every_backend, or_reinforce_case


def train(*args, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "ann_core", "train", *map(str, args)], capture_output=True,
                          text=True, **kw)


def test_worker_processes_and_ray_give_the_networks_of_one_process(tmp_path):
    case = or_reinforce_case(tmp_path, generations=3)
    (one_net, one), *others = on_every_backend(lambda backend: evolve_case(case, backend))
    for other_net, other in others:
        assert other.fitness == one.fitness and other.theta == one.theta
        assert all(np.array_equal(other_net.links[k].W, one_net.links[k].W) for k in one_net.links)


def test_the_command_line_resumes_where_it_stopped(tmp_path):
    straight = tmp_path / "straight.net.yml"
    p = train(or_reinforce_case(tmp_path, generations=8), "-o", straight, "--workers", "1", "--plot", tmp_path / "c.png")
    assert p.returncode == 0, p.stderr
    assert "update 8/8: fitness" in p.stdout and "training-reinforce" in p.stdout
    assert (tmp_path / "c.png").read_bytes()[:4] == b"\x89PNG"
    resumed = tmp_path / "resumed.net.yml"
    assert train(or_reinforce_case(tmp_path, generations=3), "-o", resumed, "-q", "--workers", "1").returncode == 0
    again = train(or_reinforce_case(tmp_path, generations=8), "-o", resumed, "--workers", "1", "--resume")
    assert again.returncode == 0, again.stderr
    assert "3 generation(s) done" in again.stdout and "update 4/8" in again.stdout and "update 3/8" not in again.stdout
    a, b = serialize.load(straight), serialize.load(resumed)
    assert a.meta["evolution"]["fitness"] == b.meta["evolution"]["fitness"]
    assert a.meta["evolution"]["theta"] == b.meta["evolution"]["theta"]
    assert all(np.array_equal(a.links[k].W, b.links[k].W) for k in a.links)
    # a CMA-ES case does not resume a REINFORCE run
    cma = tmp_path / "cma.yml"
    cma.write_text(or_reinforce_case(tmp_path, generations=8).read_text().replace("training-reinforce", "training-evolution")
                   .replace("    learning_rate: 0.1\n", ""))
    p = train(cma, "-o", resumed, "--resume", "--workers", "1")
    assert p.returncode == 2 and "meta.evolution" in p.stderr and "method" in p.stderr


@pytest.mark.parametrize("mode, line, field, words", [
    ("training-reinforce", "learning_rate: -0.1", "tasks.0.learning_rate", "positive"),
    ("training-reinforce", "population: 1", "tasks.0.population", "2 rollouts"),
    ("training-evolution", "learning_rate: 0.1", "tasks.0.learning_rate", "training-reinforce only"),
    ("training-evolution", "noise: always", "tasks.0.noise", "training-reinforce only"),
    ("training-reinforce", "noise: sometimes", "tasks.0.noise", "nonzero-input"),
    ("training-backpropagation", "learning_rate: 0.1", "tasks.0.learning_rate", "training-reinforce only"),
])
def test_bad_reinforce_tasks_are_one_line_naming_the_field(tmp_path, mode, line, field, words):
    case = tmp_path / "bad.yml"
    fitness = "    fitness: rows\n" if mode != "training-backpropagation" else ""
    case.write_text(f"script: learn_xor\ntasks:\n  - mode: {mode}\n{fitness}    {line}\n"
                    f"    input: {INPUT}\n    output: {OR}\n")
    out = tmp_path / "never.net.yml"
    p = train(case, "-o", out)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert str(case) in p.stderr and field in p.stderr and words in p.stderr
    assert not out.exists()
