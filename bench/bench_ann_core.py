"""Benchmark: ann_core against PyTorch (CPU) on the report's three training tasks.

Both sides train the same topology (script's layers, logistic hidden layer, bias nodes,
linear output) with the same per-sample gradient steps and the same number of epochs;
the figure is wall time per epoch, and the ratio torch / ann_core.  ann_core's epoch is
the compiled one (ann_core/ann_core/chain_epoch.py); its numpy per-sample steps are measured too,
and the first call's cost (numba's cache load, or the compilation on a first run).  Also: one forward
pass of the avoidance network.  Run with `make bench` (installs torch==2.13.0 in .venv).
"""
from __future__ import annotations

import time
from importlib import resources
from pathlib import Path

import numpy as np

from ann_core.case import load_case
from ann_core.network import generate

import results

PKG = Path(str(resources.files("ann_core")))            # the package folder: its cases/ and scripts/
EPOCHS = 200


def best_of(fn, repeats: int = 3) -> float:
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def ann_core_epoch_cost(name: str) -> tuple[float, float]:
    """(train_epoch, its first call): the compiled epoch, and what its first use costs
    in a fresh network (numba's cache load, or the compilation on a first run)."""
    case = load_case(PKG / "cases" / f"{name}.yml")
    task = case.tasks[0]
    net = generate(case.script, seed=0)
    t0 = time.perf_counter()
    net.train_epoch(task.inputs, task.outputs)
    first = time.perf_counter() - t0

    def train():
        for _ in range(EPOCHS):
            net.train_epoch(task.inputs, task.outputs)
    return best_of(train) / EPOCHS, first


def numpy_epoch_cost(name: str) -> float:
    """The same epoch as numpy per-sample steps (backprop_step, row by row)."""
    case = load_case(PKG / "cases" / f"{name}.yml")
    task = case.tasks[0]
    net = generate(case.script, seed=0)

    def train():
        for _ in range(EPOCHS):
            for x, t in zip(task.inputs, task.outputs):
                net.backprop_step(x, t)
    return best_of(train) / EPOCHS


def torch_epoch_cost(name: str) -> float:
    import torch

    case = load_case(PKG / "cases" / f"{name}.yml")
    task = case.tasks[0]
    sizes = [case.script.layers[n].size for n in case.script.order]
    rates = [link.learning_rate for link in case.script.links.values()]
    lin1, lin2 = torch.nn.Linear(sizes[0], sizes[1]), torch.nn.Linear(sizes[1], sizes[2])
    opt = torch.optim.SGD([{"params": lin1.parameters(), "lr": rates[0]},
                           {"params": lin2.parameters(), "lr": rates[1]}])
    X = torch.tensor(task.inputs, dtype=torch.float64)
    T = torch.tensor(task.outputs, dtype=torch.float64)
    lin1.double()
    lin2.double()

    def train():
        for _ in range(EPOCHS):
            err = 0.0
            for x, t in zip(X, T):
                opt.zero_grad()
                y = lin2(torch.sigmoid(lin1(x)))
                loss = 0.5 * torch.sum((y - t) ** 2)
                loss.backward()
                opt.step()
                err += 2.0 * loss.item()   # total squared error, as ann_core reports
    return best_of(train) / EPOCHS


def forward_cost_us() -> tuple[float, float]:
    case = load_case(PKG / "cases" / "avoidance.yml")
    net = generate(case.script, seed=0)
    x = case.tasks[0].inputs[3]
    n = 20000
    t = best_of(lambda: [net.run(x) for _ in range(n)]) / n * 1e6
    import torch
    lin1, lin2 = torch.nn.Linear(6, 6).double(), torch.nn.Linear(6, 2).double()
    xt = torch.tensor(x)
    with torch.no_grad():
        tt = best_of(lambda: [lin2(torch.sigmoid(lin1(xt))) for _ in range(n // 10)]) / (n // 10) * 1e6
    return t, tt


def main() -> None:
    import torch
    torch.set_num_threads(1)
    print(f"numpy {np.__version__}, torch {torch.__version__} (CPU, 1 thread), {EPOCHS} epochs, best of 3")
    print(f"{'task':<10} {'ann_core us/epoch':>18} {'numpy steps':>12} {'torch us/epoch':>15} "
          f"{'torch/ann_core':>15} {'first call':>11}")
    figures: dict = {"epoch_us": {}}
    for name in ("learn_xor", "avoidance", "seek"):
        (a, first), n, t = ann_core_epoch_cost(name), numpy_epoch_cost(name), torch_epoch_cost(name)
        print(f"{name:<10} {a * 1e6:>18.1f} {n * 1e6:>12.1f} {t * 1e6:>15.1f} {t / a:>14.1f}x "
              f"{first * 1e3:>9.1f}ms")
        figures["epoch_us"][name] = {"ann_core": round(a * 1e6, 2), "numpy_steps": round(n * 1e6, 2),
                                     "torch": round(t * 1e6, 2), "torch_to_ann_core": round(t / a, 2),
                                     "first_call_ms": round(first * 1e3, 2)}
    fa, ft = forward_cost_us()
    fn = numpy_forward_us()
    print(f"avoidance forward pass: ann_core {fa:.1f} us, a plain numpy loop {fn:.1f} us, torch {ft:.1f} us "
          f"(target <= 5 us)")
    figures["forward_us"] = {"ann_core": round(fa, 2), "plain_numpy": round(fn, 2), "torch": round(ft, 2)}
    results.write("ann_core", figures)


def numpy_forward_us(n: int = 20000) -> float:
    """The same forward pass written directly: two products, a bias, a sigmoid."""
    case = load_case(PKG / "cases" / "avoidance.yml")
    net = generate(case.script, seed=0)
    W1, W2 = net.links["input_hidden"].W, net.links["hidden_output"].W
    x = np.append(case.tasks[0].inputs[3], 1.0)             # the same input, with its bias node

    def forward():
        h = 0.5 + 0.5 * np.tanh(0.5 * (W1 @ x))
        return W2 @ np.append(h, 1.0)
    return best_of(lambda: [forward() for _ in range(n)]) / n * 1e6


if __name__ == "__main__":
    main()
