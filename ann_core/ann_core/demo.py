"""`python -m ann_core.demo [OUTDIR]`: train and test the shipped networks from their cases.

Each shipped case is trained with the seed recorded in the shipped network, its testing
task is run and printed, and the result is saved and drawn in OUTDIR (default out/demo).
Exit 0 when every testing task passes.
"""
from __future__ import annotations

import sys
from importlib import resources
from pathlib import Path

import numpy as np

from ann_core import serialize
from ann_core.cli import main as cli_main
from ann_core.draw import draw

CASES = ("learn_xor", "avoidance", "seek", "wander")
SAME_WITHIN = 1e-9           # weights this close to the shipped ones count as the same network


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0] if argv else "out/demo")
    pkg = Path(str(resources.files("ann_core")))
    code = 0
    for name in CASES:
        case = pkg / "cases" / f"{name}.yml"
        shipped = serialize.load(pkg / "networks" / f"{name}.net.yml")
        seed = int(shipped.meta.get("seed", 0))
        net_file = out / f"{name}.net.yml"
        print(f"== {name}: python -m ann_core train {case.relative_to(pkg.parent)} "
              f"-o {net_file} --seed {seed}")
        code = max(code, cli_main(["train", str(case), "-o", str(net_file), "--seed", str(seed)]))
        trained = serialize.load(net_file)
        # Float noise between numpy builds moves the last bits; anything larger is a change.
        diff = max(float(np.abs(trained.links[k].W - shipped.links[k].W).max()) for k in shipped.links)
        print(f"   {'the same as' if diff <= SAME_WITHIN else 'differs from'} the shipped network "
              f"ann_core/networks/{name}.net.yml (largest weight difference {diff:.1g})")
        print(f"   picture: {draw(trained, out / f'{name}.png', title=f'{name} (trained)')}\n")
    print("all testing tasks passed" if code == 0 else "a testing task failed")
    return code


if __name__ == "__main__":
    sys.exit(main())
