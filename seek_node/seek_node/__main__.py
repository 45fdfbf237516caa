"""`python -m seek_node`, and the `seek_node` executable (`ros2 run seek_node seek_node`)."""
import sys

from epuck_common.node_main import quiet_start


def main() -> int:
    quiet_start()            # before the node's imports: a Ctrl-C during them exits quietly
    from seek_node.seek_node import main as node_main  # noqa: E402 (after quiet_start, on purpose)
    return node_main()


if __name__ == "__main__":
    sys.exit(main())
