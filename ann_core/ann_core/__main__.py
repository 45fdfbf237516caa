import sys

from ann_core.cli import main

sys.exit(main())
