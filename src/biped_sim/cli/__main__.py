"""`python -m biped_sim.cli`: the `biped-sim` command."""

import sys

from biped_sim.cli import main

sys.exit(main())
