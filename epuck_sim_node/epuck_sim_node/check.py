"""`python -m epuck_sim_node.check FILE...`: validate world files without starting anything.

Each file is built as the simulator builds it (a `random` section is placed too); prints
one line per file, `error: ...` and exit code 2 for a bad one.
"""
from __future__ import annotations

import sys

from epuck_sim_node.world import World
from epuck_sim_node.world_config import load_world
from safeio.errors import check_each


def describe(path: str) -> str:
    world = World(load_world(path))
    c = world.config
    return (f"world: {c.arena_width:g} x {c.arena_height:g} m arena, {len(c.blocks)} blocks, "
            f"{len(c.walls)} walls, target {c.target or 'none'}")


def main(argv: list[str] | None = None) -> int:
    files = sys.argv[1:] if argv is None else argv
    if not files:
        print("usage: python -m epuck_sim_node.check FILE...", file=sys.stderr)
        return 2
    return check_each(files, describe)


if __name__ == "__main__":
    sys.exit(main())
