"""ann_core's training-evolution mode: CMA-ES over the plastic weights, on every backend,
saved after every generation and resumable (no simulator: the `rows` fitness)."""
import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from ann_core import serialize
from ann_core.backends import RayBackend

from helpers import XOR_ROWS, evolve_case, on_every_backend, xor_evolution_case


def train(*args, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "ann_core", "train", *map(str, args)], capture_output=True,
                          text=True, **kw)


def test_worker_processes_and_ray_give_the_networks_of_one_process(tmp_path):
    case = xor_evolution_case(tmp_path, generations=4)
    (one_net, one), *others = on_every_backend(lambda backend: evolve_case(case, backend))
    for other_net, other in others:
        assert other.fitness == one.fitness
        assert all(np.array_equal(other_net.links[k].W, one_net.links[k].W) for k in one_net.links)


def test_a_local_ray_listens_on_loopback_only():
    from netcheck import listening_addresses, pids_matching
    ray = RayBackend(workers=2)
    try:
        pids = pids_matching("raylet", "gcs_server", "/ray/", "ray::") | {os.getpid()}
        listening = listening_addresses(pids)
    finally:
        ray.close()
    assert len(listening) >= 3, f"found too few Ray listeners to check: {listening}"   # gcs, raylet, driver...
    assert set().union(*listening.values()) == {"127.0.0.1"}, listening


def test_the_command_line_saves_every_generation_and_a_resumed_run_is_the_uninterrupted_one(tmp_path):
    straight = tmp_path / "straight.net.yml"
    assert train(xor_evolution_case(tmp_path, generations=10), "-o", straight, "-q", "--workers", "1").returncode == 0
    resumed = tmp_path / "resumed.net.yml"
    first = train(xor_evolution_case(tmp_path, generations=4), "-o", resumed, "-q", "--workers", "1",
                  "--plot", tmp_path / "curve.png")
    assert first.returncode == 0, first.stderr
    assert serialize.load(resumed).meta["evolution"]["generations_done"] == 4
    assert (tmp_path / "curve.png").read_bytes()[:4] == b"\x89PNG"
    again = train(xor_evolution_case(tmp_path, generations=10), "-o", resumed, "--workers", "1", "--resume")
    assert again.returncode == 0, again.stderr
    assert "resuming from" in again.stdout and "4 generation(s) done" in again.stdout
    assert "generation 5/10" in again.stdout and "generation 4/10" not in again.stdout
    a, b = serialize.load(straight), serialize.load(resumed)
    assert a.meta["evolution"]["fitness"] == b.meta["evolution"]["fitness"]
    assert all(np.array_equal(a.links[k].W, b.links[k].W) for k in a.links)


def test_an_interrupted_run_keeps_its_best_network(tmp_path):
    out = tmp_path / "net.yml"
    p = subprocess.Popen([sys.executable, "-m", "ann_core", "train", str(xor_evolution_case(tmp_path, 100000, 40)),
                          "-o", str(out), "--workers", "1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    for line in p.stdout:
        if line.startswith("generation 3/"):
            break
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130
    assert f"the best network so far is in {out}" in err and "Traceback" not in err
    saved = serialize.load(out)
    assert saved.meta["evolution"]["generations_done"] >= 3


@pytest.mark.parametrize("body, field, words", [
    ("fitness: nosuch", "tasks.0.fitness", "no fitness provider 'nosuch'"),
    ("fitness: rows\n    population: 1", "tasks.0.population", "at least 2"),
    ("fitness: rows\n    epochs: 10", "tasks.0.epochs", "no 'epochs'"),
    ("fitness: rows\n    options: {speed: 3}", "tasks.0.options", "speed"),
    ("fitness: rows\n    generations: 100000\n    population: 10000", "tasks.0.generations", "episodes"),
    ("sigma: -1\n    fitness: rows", "tasks.0.sigma", "positive"),
    ("fitness: rows\n    resample: true", "tasks.0.resample", "needs validation episodes"),
    ("fitness: rows\n    validation: 2\n    resample: 1", "tasks.0.resample", "true or false"),
])
def test_bad_evolution_tasks_are_one_line_naming_the_field(tmp_path, body, field, words):
    case = tmp_path / "bad.yml"
    case.write_text(f"script: learn_xor\ntasks:\n  - mode: training-evolution\n    {body}\n"
                    + textwrap.indent(textwrap.dedent(XOR_ROWS), "    "))
    out = tmp_path / "never.net.yml"
    p = train(case, "-o", out)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert str(case) in p.stderr and field in p.stderr and words in p.stderr
    assert not out.exists()


def test_evolution_keys_belong_to_the_evolution_mode_only(tmp_path):
    case = tmp_path / "bad.yml"
    case.write_text("script: learn_xor\ntasks:\n  - mode: training-backpropagation\n    population: 4\n"
                    + textwrap.indent(textwrap.dedent(XOR_ROWS), "    "))
    p = train(case, "-o", tmp_path / "x.yml")
    assert p.returncode == 2 and "tasks.0.population" in p.stderr and "training-evolution and training-reinforce only" in p.stderr


def test_resume_refuses_a_file_of_another_run(tmp_path):
    out = tmp_path / "net.yml"
    assert train(xor_evolution_case(tmp_path, generations=2), "-o", out, "-q", "--workers", "1").returncode == 0
    other = xor_evolution_case(tmp_path, generations=3, population=6)
    p = train(other, "-o", out, "--resume", "--workers", "1")
    assert p.returncode == 2 and "meta.evolution" in p.stderr and "population" in p.stderr


def test_fitnesses_lists_the_registry():
    p = subprocess.run([sys.executable, "-m", "ann_core", "fitnesses"], capture_output=True, text=True)
    assert p.returncode == 0 and p.stdout.startswith("epuck-avoid") or "rows:" in p.stdout
    assert "rows:" in p.stdout
