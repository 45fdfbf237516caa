import sys

from .wander_node import main

sys.exit(main())
