import sys

from epuck_common.node_main import quiet_start

quiet_start()                # before the imports: a Ctrl-C during them exits quietly

from seek_node.seek_node import main  # noqa: E402

sys.exit(main())
