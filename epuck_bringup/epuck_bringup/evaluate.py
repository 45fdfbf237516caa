"""`python -m epuck_bringup.evaluate`: the evaluation's former name, kept as an alias of
`python -m epuck_eval.evaluate` (same options, `--ros` included)."""
import sys

from epuck_eval.evaluate import main

if __name__ == "__main__":
    sys.exit(main())
