"""`python -m epuck_gym.learn` (make learn), in miniature: DAgger's iterations write
ordinary ann_core case files and networks, the same seed gives the same networks, a
resumed run is the run that was not stopped, Ctrl-C keeps the best so far, bad options
are refused with exit code 2."""
import json

import numpy as np
import pytest

from ann_core.cli import main as ann_core_main
from epuck_eval.controllers import LearnedController
from epuck_gym import learn

TINY = ["--episodes", "2", "--validation", "2", "--epochs", "5", "--budget", "6"]


def _files(folder):
    return {f.name: f.read_text() for f in sorted(folder.glob("*.yml"))}


def test_learning_writes_cases_and_networks_and_is_reproducible_and_resumable(tmp_path, capsys):
    a, b = tmp_path / "a", tmp_path / "b"
    assert learn.main([str(a), "--iterations", "2", *TINY]) == 0
    assert learn.main([str(b), "--iterations", "1", *TINY]) == 0
    assert learn.main([str(b), "--iterations", "2", "--resume", *TINY]) == 0
    assert _files(a / "latest") == _files(b / "latest")             # resumed = not stopped, to the byte
    doc = json.loads((a / "learn.json").read_text())
    assert [r["iteration"] for r in doc["iterations"]] == [0, 1] and doc["iterations"][0]["beta"] == 1.0
    assert doc["iterations"][1]["rows"] > doc["iterations"][0]["rows"] > 0
    assert (a / "learning.png").stat().st_size > 0
    for name in ("avoid", "seek", "fusion"):
        assert ann_core_main(["check", str(a / "best" / f"{name}.yml")]) == 0
    controller = LearnedController(networks=str(a / "best"))
    v, w = controller.command(0, np.full(8, np.inf), np.zeros((39, 52, 3), dtype=np.uint8))
    assert np.isfinite(v) and np.isfinite(w)


@pytest.mark.parametrize("memory, width", [("lost", 9), ("trace", 17)])
def test_a_seek_network_with_memory_reads_it_and_a_resumed_run_keeps_it(tmp_path, capsys, memory, width):
    from ann_core import serialize
    assert learn.main([str(tmp_path), "--iterations", "1", "--memory", memory, *TINY]) == 0
    assert learn.main([str(tmp_path), "--iterations", "2", "--resume", *TINY]) == 0
    assert json.loads((tmp_path / "learn.json").read_text())["config"]["memory"] == memory
    assert serialize.load(tmp_path / "latest" / "seek.net.yml").input.size == width
    case = (tmp_path / "latest" / "seek.yml").read_text()
    assert "'lost'" in case and ("'trace0'" in case) == (memory == "trace")
    controller = LearnedController(networks=str(tmp_path / "latest"))
    blank = np.zeros((39, 52, 3), dtype=np.uint8)
    for t in range(3):
        assert np.all(np.isfinite(controller.command(t * 64_000_000, np.full(8, np.inf), blank)))
    assert controller.seek.lost > 0


def test_ctrl_c_keeps_the_best_so_far(tmp_path, monkeypatch, capsys):
    real = learn.iterate

    def stop_at_second(out, data, config, iteration, controller, bar):
        if iteration == 1:
            raise KeyboardInterrupt
        return real(out, data, config, iteration, controller, bar)
    monkeypatch.setattr(learn, "iterate", stop_at_second)
    assert learn.main([str(tmp_path), "--iterations", "3", *TINY]) == 130
    assert "the best so far" in capsys.readouterr().err
    assert len(json.loads((tmp_path / "learn.json").read_text())["iterations"]) == 1
    assert (tmp_path / "best" / "fusion.net.yml").is_file()


@pytest.mark.parametrize("argv, words", [
    (["--iterations", "0"], "--iterations: must be at least 1"),
    (["--budget", "-1"], "--budget: must be in"),
    (["--resume"], "nothing to resume"),
    (["--family", "nosuch"], "--family: unknown family 'nosuch'"),
])
def test_bad_options_are_refused(tmp_path, capsys, argv, words):
    assert learn.main([str(tmp_path / "x"), *argv]) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("text, words", [
    ('{"config": {"iterations": 10, "trace": false}}', "written by another version of make learn (it has trace)"),
    ("{not json", "not a learn.json of make learn"),
    ('{"iterations": []}', "not a learn.json of make learn"),
])
def test_a_learn_json_it_cannot_go_on_from_is_refused_before_any_work(tmp_path, capsys, text, words):
    (tmp_path / "learn.json").write_text(text)
    assert learn.main([str(tmp_path), "--resume", *TINY]) == 2
    err = capsys.readouterr().err
    assert f"{tmp_path / 'learn.json'}: config: " in err and words in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["learn.json"]          # nothing written


def test_the_learned_fusion_fitness_scores_an_episode_and_refuses_a_bad_folder(tmp_path):
    from epuck_control import learned
    from epuck_gym.fitness import LEARNED_FUSION
    options = dict(LEARNED_FUSION.options, budget_s=8.0)
    assert LEARNED_FUSION.check(options) is None
    score, steps = LEARNED_FUSION(learned.load("fusion"), 0, options)
    assert np.isfinite(score) and 0 < steps <= 125
    assert "networks:" in LEARNED_FUSION.check(dict(options, networks=str(tmp_path)))


def test_learn_then_evolve_or_reinforce_the_fusion_network(tmp_path, capsys):
    """--evolve and --reinforce: CMA-ES and REINFORCE (ann_core's training-evolution and
    training-reinforce, fitness epuck-learned-fusion) on the best fusion network inside the
    learned controller; each result loads and drives."""
    from ann_core import serialize
    out = tmp_path / "learn"
    assert learn.main([str(out), "--iterations", "1", "--episodes", "2", "--validation", "2", "--epochs", "5",
                       "--budget", "3", "--evolve", "1", "--reinforce", "1", "--workers", "1"]) == 0
    assert capsys.readouterr().out.count("python -m ann_core train") == 2
    for method, mode in (("evolved", "training-evolution"), ("reinforced", "training-reinforce")):
        case = (out / method / f"{method}_fusion.yml").read_text()
        assert "epuck-learned-fusion" in case and f"mode: {mode}" in case
        evo = serialize.load(out / method / "fusion.net.yml").meta["evolution"]
        assert evo["generations_done"] == 1 and evo["env_steps"] > 0
        controller = LearnedController(networks=str(out / method))
        v, w = controller.command(0, np.full(8, np.inf), np.zeros((39, 52, 3), dtype=np.uint8))
        assert np.isfinite(v) and np.isfinite(w)


def test_ship_copies_the_result_and_drops_the_folder_it_was_run_beside(tmp_path, monkeypatch):
    out = tmp_path / "out"
    (out / "reinforced").mkdir(parents=True)
    (out / "reinforced" / "reinforced_fusion.yml").write_text("    options: {networks: '/tmp/x/best', budget_s: 40.0}\n")
    (out / "reinforced" / "fusion.net.yml").write_text("format: ann_core-network\n")
    (out / "learn.json").write_text("{}\n")
    monkeypatch.setattr(learn.resources, "files", lambda package: tmp_path / "pkg")
    target = learn.ship(out, "reinforced")
    assert target == tmp_path / "pkg" / "networks" / "learned"
    assert (target / "reinforced_fusion.yml").read_text() == "    options: {budget_s: 40.0}\n"
    assert (target / "fusion.net.yml").is_file() and (target / "learn.json").is_file()
