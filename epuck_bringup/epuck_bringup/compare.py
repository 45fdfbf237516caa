"""`python -m epuck_bringup.compare`: the comparison's former name, kept as an alias of
`python -m epuck_eval.compare` (same options)."""
import sys

from epuck_eval.compare import main

if __name__ == "__main__":
    sys.exit(main())
