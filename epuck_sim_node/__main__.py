import sys

from .sim_node import main

sys.exit(main())
