"""`python -m arbiter_node`, and the `arbiter_node` executable (`ros2 run arbiter_node arbiter_node`)."""
import sys

from epuck_common.node_main import quiet_start


def main() -> int:
    quiet_start()            # before the node's imports: a Ctrl-C during them exits quietly
    from arbiter_node.arbiter_node import main as node_main  # noqa: E402 (after quiet_start, on purpose)
    return node_main()


if __name__ == "__main__":
    sys.exit(main())
