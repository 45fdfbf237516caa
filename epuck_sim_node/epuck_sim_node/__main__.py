"""`python -m epuck_sim_node`, and the `epuck_sim_node` executable (`ros2 run epuck_sim_node epuck_sim_node`)."""
import sys

from epuck_common.node_main import quiet_start


def main() -> int:
    quiet_start()            # before the node's imports: a Ctrl-C during them exits quietly
    from epuck_sim_node.sim_node import main as node_main  # noqa: E402 (after quiet_start, on purpose)
    return node_main()


if __name__ == "__main__":
    sys.exit(main())
