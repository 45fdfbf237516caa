"""Teach mode (epuck_gym/teach.py): a pause asks until it gets an answer, the expert as
teacher adds its answers to the case files and the networks train on, teach.json tells
what happened, bad options are refused with exit code 2."""
import json

import numpy as np
import pytest

from epuck_gym import learn, teach

TINY = ["--episodes", "2", "--validation", "1", "--epochs", "5", "--budget", "6", "--iterations", "1"]


@pytest.fixture(scope="module")
def networks(tmp_path_factory):
    out = tmp_path_factory.mktemp("learned")
    assert learn.main([str(out), *TINY]) == 0
    return out / "best"


@pytest.mark.parametrize("text, got", [
    ("a", ("accept", (0.1, 0.2))), ("accept", ("accept", (0.1, 0.2))), (" s ", ("skip", None)),
    ("0.5 -0.5", ("wheels", (0.5, -0.5))), ("1 -1", ("wheels", (1.0, -1.0))),
    ("2 0", None), ("x", None), ("0.5", None), ("nan nan", None), ("", None), ("0.1 0.2 0.3", None)])
def test_answers(text, got):
    assert teach.parse_answer(text, (0.1, 0.2)) == got


def test_a_bad_answer_is_asked_again_and_the_pause_is_drawn(tmp_path):
    from epuck_gym.worlds import world_set
    from epuck_sim_node.world import World
    answers, said = iter(["x", "1 2", "0.3 0.4"]), []
    teacher = teach.HumanTeacher(tmp_path / "pause.png", read=lambda prompt: next(answers), write=said.append)
    world = World(world_set(("open-2",), 1).config(0), seed=0)
    situation = teach.Situation(1.0, "stuck", np.full(8, np.inf), np.zeros(8), (0.1, 0.1), (0.2, -0.2),
                                (0.3, -0.1), (0.5, 0.5))
    assert teacher.answer(situation, world) == ("wheels", (0.3, 0.4))
    assert sum("not an answer" in s for s in said) == 2 and "expert: +0.50 +0.50" in said[0]
    assert (tmp_path / "pause.png").stat().st_size > 0


def test_the_expert_teacher_adds_examples_and_the_networks_learn_them(networks, tmp_path):
    out = tmp_path / "teach"
    rows_before = learn.read_data(networks).label.shape[0]
    assert teach.main(["--episodes", "2", "--seed", "3", "--teacher", "expert", "--budget", "12", "--stuck", "1",
                       "--epochs", "3", "--networks", str(networks), "--out", str(out)]) == 0
    doc = json.loads((out / "teach.json").read_text())
    assert doc["examples_added"] == sum(p["wheels"] is not None for p in doc["pauses"]) > 0
    assert {p["reason"] for p in doc["pauses"]} <= {"collision", "stuck", "key"}
    assert all(p["wheels"] == p["expert"] for p in doc["pauses"])
    assert 0.0 <= doc["success_before"] <= 1.0 and 0.0 <= doc["success_after"] <= 1.0
    assert learn.read_data(out).label.shape[0] == rows_before + doc["examples_added"]
    assert (out / "fusion.net.yml").read_text() != (networks / "fusion.net.yml").read_text()


@pytest.mark.parametrize("argv, words", [
    (["--episodes", "0"], "--episodes: must be at least 1"),
    (["--stuck", "0"], "--stuck: must be in"),
    (["--world", "no/such.yml"], "no/such.yml"),
])
def test_bad_options_are_refused(tmp_path, capsys, argv, words):
    assert teach.main([*argv, "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_networks_from_a_folder_without_them_are_refused(tmp_path, capsys):
    assert teach.main(["--networks", str(tmp_path), "--out", str(tmp_path / "o")]) == 2
    assert "no avoid.yml" in capsys.readouterr().err



def test_an_example_trains_the_networks_as_their_case_files_read_back_would(networks, tmp_path):
    """Teach mode trains from the rows in hand, not the files read back: the same networks."""
    import copy
    import shutil
    shutil.copytree(networks, tmp_path / "n")
    lesson = teach.Lesson(tmp_path / "n", teach.TeachConfig(epochs=3))
    before = copy.deepcopy(lesson.nets)
    lesson.add(np.full(6, 0.3), np.r_[np.full(8, 0.1), np.zeros(9)], (0.5, -0.25))
    for name in ("avoid", "seek", "fusion"):
        oracle, _ = learn.train(tmp_path / "n", name, 0, start=before[name], epochs=3)     # from the file
        assert all(np.array_equal(a, b) for a, b in zip(oracle.weights().values(), lesson.nets[name].weights().values()))
