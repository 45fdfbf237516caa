import sys

from .seek_node import main

sys.exit(main())
