"""`python -m ann_core train/test/check/show`, as a user runs them."""
import subprocess
import sys

from ann_core import serialize
from paths import package_dir

PKG = package_dir("ann_core")


def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "ann_core", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, timeout=300)


def test_train_saves_prints_the_table_and_exits_0(tmp_path):
    out = tmp_path / "xor.net.yml"
    r = run("train", PKG / "cases" / "learn_xor.yml", "-o", out, "--seed", "1")
    assert r.returncode == 0, r.stderr
    assert "reached the threshold 0.01" in r.stdout
    assert "testing task 2" in r.stdout and "PASS" in r.stdout
    for row in ("0 0", "0 1", "1 0", "1 1"):
        assert row in r.stdout
    assert "epoch" in r.stderr                                   # the progress bar
    net = serialize.load(out)
    assert net.meta["seed"] == 1 and net.meta["trained_epochs"] > 0
    assert net.meta["case"] == "ann_core/cases/learn_xor.yml"   # a packaged case: the same name everywhere


def test_train_default_output_is_networks_folder_of_cwd(tmp_path):
    r = run("train", PKG / "cases" / "learn_xor.yml", "--seed", "1", "-q", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "networks" / "learn_xor.net.yml").is_file()


def test_process_level_error_is_one_line_without_traceback(tmp_path):
    bad = tmp_path / "bad.yml"
    bad.write_text("class: text\nscript: learn_xor\ntasks: []\n")
    r = run("train", bad, "-o", tmp_path / "out.yml")
    assert r.returncode == 2
    assert r.stderr.strip() == f"error: {bad}:3: tasks: the task list is empty"
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "out.yml").exists()
