"""`python -m epuck_gym.learn --evolve G` as a user types it: DAgger, then CMA-ES
(ann_core's training-evolution, fitness epuck-learned-fusion) on the best fusion network
inside the learned controller, in worker processes; the result loads and drives."""
import subprocess
import sys

import numpy as np

from ann_core import serialize
from epuck_eval.controllers import LearnedController


def test_learn_then_evolve_the_fusion_network(tmp_path):
    out = tmp_path / "learn"
    p = subprocess.run([sys.executable, "-m", "epuck_gym.learn", str(out), "--iterations", "1", "--episodes", "2",
                        "--validation", "2", "--epochs", "5", "--budget", "5", "--evolve", "2"],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    assert "python -m ann_core train" in p.stdout and "epuck-learned-fusion" in (out / "evolved" / "evolve_fusion.yml").read_text()
    evo = serialize.load(out / "evolved" / "fusion.net.yml").meta["evolution"]
    assert evo["generations_done"] == 2 and evo["env_steps"] > 0
    controller = LearnedController(networks=str(out / "evolved"))
    v, w = controller.command(0, np.full(8, np.inf), np.zeros((39, 52, 3), dtype=np.uint8))
    assert np.isfinite(v) and np.isfinite(w)
