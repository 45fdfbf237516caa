"""`python -m epuck_eval.evaluate`: worlds and families, SPL, metrics, workers, JSON."""
import json


from epuck_eval.evaluate import main


def test_parallel_workers_give_the_serial_results(tmp_path):
    runs = []
    for workers in ("1", "2"):
        out = tmp_path / f"w{workers}.json"
        assert main(["--family", "behind", "--episodes", "3", "--budget", "40", "--workers", workers,
                     "--controller", "ann", "braitenberg", "--json", str(out)]) == 0
        runs.append(json.loads(out.read_text()))
    assert [s["controller"] for s in runs[0]] == ["ann", "braitenberg"]
    assert runs[0] == runs[1]
