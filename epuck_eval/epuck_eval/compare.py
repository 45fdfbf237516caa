"""`python -m epuck_eval.compare --baseline A.json... --other B.json...`: are two
controllers (or two pairs of networks) different, episode by episode?

`evaluate --json` writes one row per episode; two runs on the same worlds and noise seeds
(the same `--family/--worlds`, `--episodes`, `--seeds`, `--seed`) hold the same episodes,
and the comparison pairs them by (world, noise seed, robot).  Pairing matters: most
episodes end the same way with either controller, so the spread of the *differences* is
far smaller than that of the scores, and a difference of a few failures in thousands of
episodes is told from chance only by the episodes that ended differently.

For each measure, the other's minus the baseline's, the mean over the n paired episodes
with a 95 % interval (t distribution of the paired differences) and a two-sided p value:
  success     McNemar's exact test: of the episodes only one side reached, how many were
              the other's (binomial, p = 1/2 under no difference)
  SPL         the paired t test
  collisions  the sign test on the episodes whose collision counts differ
A measure is called higher or lower when p < 0.05, otherwise "no difference shown" (which
is not "the same": with failures of 0.5 %, thousands of episodes tell apart only a change
of a third or more).  No ROS here.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Sequence

from safeio import atomic
from safeio.errors import InputError

ALPHA = 0.05


@dataclass(frozen=True)
class Difference:
    """One measure, other minus baseline, over the paired episodes."""
    baseline: float          # the baseline's mean (success: the rate; collisions: per episode)
    other: float
    mean: float              # mean paired difference
    low: float               # 95 % interval of `mean`
    high: float
    p: float                 # two-sided
    test: str
    detail: str = ""         # what the test counted

    @property
    def verdict(self) -> str:
        if self.p < ALPHA:
            return "higher" if self.mean > 0 else "lower"
        return "no difference shown"


@dataclass(frozen=True)
class Comparison:
    episodes: int            # paired
    unpaired: int            # episodes in one side only (left out)
    success: Difference
    spl: Difference
    collisions: Difference
    families: dict           # family -> {episodes, failures (baseline, other), spl (baseline, other)}


def _interval(d: Sequence[float]) -> tuple[float, float, float, float]:
    """Mean, 95 % interval and the t test's two-sided p of paired differences d."""
    from scipy import stats
    n = len(d)
    mean = sum(d) / n
    if n < 2:
        return mean, math.nan, math.nan, 1.0
    var = sum((x - mean) ** 2 for x in d) / (n - 1)
    if var == 0:
        return mean, mean, mean, 1.0 if mean == 0 else 0.0
    se = math.sqrt(var / n)
    half = float(stats.t.ppf(1 - ALPHA / 2, n - 1)) * se
    p = float(2 * stats.t.sf(abs(mean) / se, n - 1))
    return mean, mean - half, mean + half, p


def _binomial_p(k: int, n: int) -> float:
    """Two-sided exact binomial p of k of n under p = 1/2 (1 when n is 0)."""
    from scipy import stats
    return float(stats.binomtest(k, n, 0.5).pvalue) if n else 1.0


class PairingError(ValueError):
    """The two runs cannot be paired; `side` is the one at fault ("baseline", "other" or
    "both")."""

    def __init__(self, message: str, side: str) -> None:
        super().__init__(message)
        self.side = side


def key(row: dict) -> tuple:
    return row["world"], row["seed"], row.get("robot", "")


def compare(baseline: Sequence[dict], other: Sequence[dict]) -> Comparison:
    """The paired comparison of two lists of `evaluate` result rows."""
    a = {key(r): r for r in baseline}
    b = {key(r): r for r in other}
    for side, rows, by_key in (("baseline", baseline, a), ("other", other, b)):
        if len(by_key) != len(rows):
            raise PairingError("an episode (world, noise seed, robot) is there twice: pool runs of different "
                               "worlds or seeds only", side)
    keys = [k for k in a if k in b]
    if not keys:
        raise PairingError("no episode is on both sides: compare runs on the same worlds and noise seeds", "both")
    unpaired = len(a) + len(b) - 2 * len(keys)
    A, B = [a[k] for k in keys], [b[k] for k in keys]
    n = len(keys)

    reached_a = [bool(r["reached_target"]) for r in A]
    reached_b = [bool(r["reached_target"]) for r in B]
    only_a = sum(x and not y for x, y in zip(reached_a, reached_b))
    only_b = sum(y and not x for x, y in zip(reached_a, reached_b))
    mean, low, high, _ = _interval([int(y) - int(x) for x, y in zip(reached_a, reached_b)])
    success = Difference(sum(reached_a) / n, sum(reached_b) / n, mean, low, high,
                         _binomial_p(only_b, only_a + only_b), "McNemar exact",
                         f"{only_a} reached by the baseline only, {only_b} by the other only")

    mean, low, high, p = _interval([y["spl"] - x["spl"] for x, y in zip(A, B)])
    spl = Difference(sum(r["spl"] for r in A) / n, sum(r["spl"] for r in B) / n, mean, low, high, p, "paired t")

    dc = [y["collisions"] - x["collisions"] for x, y in zip(A, B)]
    more, fewer = sum(d > 0 for d in dc), sum(d < 0 for d in dc)
    total_a, total_b = sum(r["collisions"] for r in A), sum(r["collisions"] for r in B)
    mean, low, high, _ = _interval(dc)
    collisions = Difference(total_a / n, total_b / n, mean, low, high, _binomial_p(more, more + fewer), "sign test",
                            f"{total_a} against {total_b}; the other collided more in {more} episodes, less in {fewer}")

    families: dict[str, dict] = {}
    for x, y in zip(A, B):
        f = families.setdefault(x.get("family", "?"), {"episodes": 0, "failures": [0, 0], "spl": [0.0, 0.0]})
        f["episodes"] += 1
        f["failures"][0] += not x["reached_target"]
        f["failures"][1] += not y["reached_target"]
        f["spl"][0] += x["spl"]
        f["spl"][1] += y["spl"]
    for f in families.values():
        f["spl"] = [round(s / f["episodes"], 4) for s in f["spl"]]
    return Comparison(n, unpaired, success, spl, collisions, dict(sorted(families.items())))


# ---- files -----------------------------------------------------------------------------

def load_rows(paths: Sequence[str], what: str) -> list[dict]:
    """The result rows of `evaluate --json` files (folders: every *.json in them), pooled;
    InputError naming the file for anything else."""
    files: list[Path] = []
    for name in paths:
        p = Path(name)
        if p.is_dir():
            found = sorted(p.glob("*.json"))
            if not found:
                raise InputError("no *.json files in this folder", file=str(p), path=what)
            files += found
        else:
            files.append(p)
    rows: list[dict] = []
    for f in files:
        try:
            doc = json.loads(f.read_text())
        except OSError as err:
            raise InputError(f"cannot read it: {err.strerror or err}", file=str(f), path=what) from None
        except (UnicodeDecodeError, json.JSONDecodeError) as err:
            raise InputError("not JSON: an `evaluate --json` file was expected", file=str(f), path=what,
                             line=err.lineno if isinstance(err, json.JSONDecodeError) else None) from None
        if isinstance(doc, list):
            if len(doc) != 1:
                names = ", ".join(str(s.get("controller")) for s in doc if isinstance(s, dict))
                raise InputError(f"holds {len(doc)} controllers ({names}): compare one controller a file "
                                 "(evaluate --controller NAME --json ...)", file=str(f), path=what)
            doc = doc[0]
        results = doc.get("results") if isinstance(doc, dict) else None
        if not isinstance(results, list):
            raise InputError("no 'results' list: an `evaluate --json` file was expected", file=str(f), path=what)
        for i, r in enumerate(results):
            if not (isinstance(r, dict) and isinstance(r.get("world"), str) and isinstance(r.get("seed"), int)
                    and isinstance(r.get("reached_target"), bool) and _number(r.get("spl"))
                    and isinstance(r.get("collisions"), int) and not isinstance(r.get("collisions"), bool)):
                raise InputError("expected world, seed, reached_target, spl and collisions",
                                 file=str(f), path=f"results.{i}")
        rows += results
    return rows


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


# ---- the table --------------------------------------------------------------------------

def format_table(c: Comparison, names: tuple[str, str] = ("baseline", "other")) -> str:
    left, right = names
    w = max(10, len(left), len(right))
    lines = [f"{c.episodes} paired episodes" + (f" ({c.unpaired} in one run only, left out)" if c.unpaired else ""),
             f"{'':<11} {left:>{w}} {right:>{w}}   {'difference (95 % interval)':<34} {'p':>6}  verdict"]

    def row(label: str, d: Difference, fmt: str, scale: float = 1.0) -> str:
        interval = (f"{d.mean * scale:+{fmt}} ({d.low * scale:+{fmt}} .. {d.high * scale:+{fmt}})"
                    if math.isfinite(d.low) else f"{d.mean * scale:+{fmt}}")
        p = f"{d.p:.3f}" if d.p >= 0.001 else "<0.001"
        return (f"{label:<11} {d.baseline * scale:>{w}{fmt}} {d.other * scale:>{w}{fmt}}   {interval:<34} "
                f"{p:>6}  {d.verdict}")

    lines.append(row("success %", c.success, ".2f", 100.0))
    lines.append(row("SPL", c.spl, ".4f"))
    lines.append(row("coll./ep.", c.collisions, ".4f"))
    lines.append(f"  success: {c.success.test}, {c.success.detail}")
    lines.append(f"  collisions: {c.collisions.test}, {c.collisions.detail}")
    lines.append(f"{'family':<12} {'episodes':>8}  failures {left} / {right}   SPL {left} / {right}")
    for name, f in c.families.items():
        lines.append(f"{name:<12} {f['episodes']:>8}  {f['failures'][0]:>8} / {f['failures'][1]:<8}"
                     f"   {f['spl'][0]:.3f} / {f['spl'][1]:.3f}")
    return "\n".join(lines)


def to_json(c: Comparison) -> dict:
    out = asdict(c)
    for k in ("success", "spl", "collisions"):
        out[k]["verdict"] = getattr(c, k).verdict
    return out


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m epuck_eval.compare",
                                description="Two evaluate --json runs on the same episodes, compared episode by "
                                            "episode: differences with 95 % intervals and p values.")
    p.add_argument("--baseline", nargs="+", required=True, metavar="JSON",
                   help="evaluate --json files (or folders of them) of the baseline, pooled")
    p.add_argument("--other", nargs="+", required=True, metavar="JSON", help="the same for the other")
    p.add_argument("--names", nargs=2, default=("baseline", "other"), metavar=("BASELINE", "OTHER"),
                   help="column names (default: baseline other)")
    p.add_argument("--json", help="also write the comparison here")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.json:
            atomic.check_target(args.json, "--json")
        a = load_rows(args.baseline, "--baseline")
        b = load_rows(args.other, "--other")
        try:
            c = compare(a, b)
        except PairingError as err:
            files = {"baseline": args.baseline, "other": args.other}.get(err.side, args.baseline + args.other)
            raise InputError(str(err), file=" ".join(files),
                             path={"baseline": "--baseline", "other": "--other"}.get(err.side, "")) from None
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(format_table(c, tuple(args.names)))
    if args.json:
        print(f"wrote {atomic.write_text(args.json, json.dumps(to_json(c), indent=2) + chr(10))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
