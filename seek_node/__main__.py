import signal
import sys

# A SIGINT while the node is still importing (Ctrl-C, or the launcher stopping a run that
# another node refused to start) exits quietly, as one after start-up does.
signal.signal(signal.SIGINT, lambda signum, frame: sys.exit(130))

from .seek_node import main  # noqa: E402

sys.exit(main())
