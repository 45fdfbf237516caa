import sys

from epuck_bringup.launcher import main

sys.exit(main())
