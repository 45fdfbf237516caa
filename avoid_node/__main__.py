import os
import signal
import sys

# A SIGINT while the node is still importing (Ctrl-C, or the launcher stopping a run that
# another node refused to start) exits at once and quietly: nothing is open yet, and an
# exception raised there could surface inside a C extension's import as its own traceback.
signal.signal(signal.SIGINT, lambda signum, frame: os._exit(130))

from .avoid_node import main  # noqa: E402

sys.exit(main())
