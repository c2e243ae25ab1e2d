"""``python -m train.sweep``: the sweep CLI, or one training trial (``--train-trial``)."""

from __future__ import annotations

import argparse
import sys

from train.sweep import add_arguments, cli
from train.sweep.run import _train_trial_main

if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--train-trial":
        sys.exit(_train_trial_main(sys.argv[1:]))
    ap = argparse.ArgumentParser(prog="python -m train.sweep", description=__doc__.splitlines()[0])
    add_arguments(ap)
    sys.exit(cli(ap.parse_args(), ap))
