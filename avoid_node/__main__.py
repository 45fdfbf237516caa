import sys

from .avoid_node import main

sys.exit(main())
