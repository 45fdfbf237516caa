import sys

from .arbiter_node import main

sys.exit(main())
