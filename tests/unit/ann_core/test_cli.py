"""`python -m ann_core train/test/check/show`, as a user runs them."""
import shutil
from pathlib import Path

from ann_core import serialize
from ann_core.cli import main
from paths import package_dir

PKG = package_dir("ann_core")


def test_a_network_names_its_case_and_start_portably(tmp_path):
    """A file of the package is `ann_core/...` in a network's meta (the shipped evolved
    networks name no machine's folders); any other file as it was given."""
    from ann_core.cli import portable
    assert portable(PKG / "networks" / "evolved" / "evolve_seek.yml") == "ann_core/networks/evolved/evolve_seek.yml"
    assert portable(tmp_path / "mine.yml") == str(tmp_path / "mine.yml")
    assert portable("cases/mine.yml") == "cases/mine.yml"
    for name in ("avoidance", "seek"):
        meta = serialize.load(PKG / "networks" / "evolved" / f"{name}.net.yml").meta
        assert meta["case"] == f"ann_core/networks/evolved/evolve_{name}.yml"
        assert meta["started_from"] == f"ann_core/networks/{name}.net.yml"


def test_train_exits_1_when_a_testing_task_fails(tmp_path, capsys):
    case = tmp_path / "short.yml"
    text = (PKG / "cases" / "learn_xor.yml").read_text().replace("epochs: 3000", "epochs: 5")
    case.write_text(text)
    shutil.copy(PKG / "scripts" / "learn_xor.yml", tmp_path / "learn_xor.yml")
    code = main(["train", str(case), "-o", str(tmp_path / "n.yml"), "-q"])
    out = capsys.readouterr().out
    assert code == 1
    assert "FAIL" in out and "epoch limit (5)" in out
    assert (tmp_path / "n.yml").is_file()                         # the network is saved anyway


def test_test_command_runs_only_testing_tasks(capsys):
    code = main(["test", str(PKG / "cases" / "seek.yml"), "--net", str(PKG / "networks" / "seek.net.yml")])
    out = capsys.readouterr().out
    assert code == 0
    assert "testing task 2" in out and "training task" not in out


def test_test_with_the_wrong_network_is_a_clear_error(capsys):
    code = main(["test", str(PKG / "cases" / "seek.yml"), "--net", str(PKG / "networks" / "avoidance.net.yml")])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert "seek.yml" in err[0] and "tasks.0.input.0" in err[0] and "5 values" in err[0]


def test_train_continues_from_a_saved_network(tmp_path, capsys):
    first = tmp_path / "a.yml"
    assert main(["train", str(PKG / "cases" / "avoidance.yml"), "-o", str(first), "-q"]) == 0
    second = tmp_path / "b.yml"
    assert main(["train", str(PKG / "cases" / "avoidance.yml"), "--net", str(first), "-o", str(second), "-q"]) == 0
    out = capsys.readouterr().out
    # already below its threshold: the continued training stops after one epoch
    assert "after 1 epochs" in out
    assert serialize.load(second).meta["trained_epochs"] == serialize.load(first).meta["trained_epochs"] + 1


def test_check_accepts_every_shipped_file(capsys):
    files = sorted(str(p) for p in PKG.glob("*/*.yml"))
    assert len(files) == 12                       # 4 scripts, 4 cases, 4 networks
    assert main(["check", *files]) == 0
    out = capsys.readouterr().out
    assert out.count(": ok, ") == 12 and "network: 6-6-2" in out and "script: ?-2-1" in out


def test_show_prints_weights_activations_and_draws(tmp_path, capsys):
    png = tmp_path / "avoid.png"
    code = main(["show", str(PKG / "networks" / "avoidance.net.yml"), "--input", "1 0 0 0 0 0",
                 "--png", str(png)])
    out = capsys.readouterr().out
    assert code == 0
    assert "link input_hidden: input -> hidden" in out and "bias" in out
    assert "activations for input 1 0 0 0 0 0" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


def test_script_resolution_order(tmp_path):
    from ann_core.case import load_case, resolve_script

    cases, scripts = tmp_path / "cases", tmp_path / "scripts"
    cases.mkdir()
    scripts.mkdir()
    case = cases / "seek.yml"
    case.write_text((PKG / "cases" / "seek.yml").read_text())
    # nothing local: the packaged script (and never the case file itself, same name)
    assert resolve_script("seek", str(case)) == Path(str(PKG / "scripts" / "seek.yml"))
    # a scripts/ folder beside the case's folder wins over the package
    bigger = (PKG / "scripts" / "seek.yml").read_text().replace("size: 5\n    activation_function: logistic",
                                                                 "size: 7\n    activation_function: logistic")
    (scripts / "seek.yml").write_text(bigger)
    assert resolve_script("seek", str(case)) == scripts / "seek.yml"
    assert load_case(case).script.layers["hidden"].size == 7
    # a script right next to the case wins over both
    (cases / "seek.yaml").write_text(bigger.replace("size: 7", "size: 4"))
    assert resolve_script("seek", str(case)) == cases / "seek.yaml"
    assert load_case(case).script.layers["hidden"].size == 4


def test_a_cases_names_go_into_the_network_and_its_picture(tmp_path, capsys):
    out = tmp_path / "avoid.net.yml"
    assert main(["train", str(PKG / "cases" / "avoidance.yml"), "-o", str(out), "-q"]) in (0, 1)
    meta = serialize.load(out).meta
    assert meta["input_names"] == ["ps5", "ps6", "ps7", "ps0", "ps1", "ps2"]
    assert meta["output_names"] == ["left wheel", "right wheel"]
    png = tmp_path / "a.png"
    assert main(["show", str(out), "--input", "1 0 0 0 0 0", "--png", str(png)]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_names_of_the_wrong_length_are_one_line(tmp_path, capsys):
    case = (PKG / "cases" / "avoidance.yml").read_text().replace("ps0, ps1, ps2]", "ps0, ps1]")
    (tmp_path / "avoidance.yml").write_text(case)
    assert main(["check", str(tmp_path / "avoidance.yml")]) == 2
    assert "names.input: expected a list of 6 names" in capsys.readouterr().err


def test_train_plots_the_error_curve_and_keeps_it_in_the_network(tmp_path, capsys):
    out, png = tmp_path / "xor.net.yml", tmp_path / "curve.png"
    assert main(["train", str(PKG / "cases" / "learn_xor.yml"), "--seed", "1", "-q", "-o", str(out),
                 "--plot", str(png)]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"
    curve = serialize.load(out).meta["error_history"]["task 1"]
    epochs = [e for e, _ in curve]
    assert epochs[0] == 1 and epochs == sorted(epochs) and len(curve) <= 201
    assert curve[-1][1] < 0.01 < curve[0][1]              # from above the threshold to below it
