"""python -m iauv_tools.mission (scripts/iauv mission)."""

import sys

from iauv_tools.mission.run import main

sys.exit(main(sys.argv[1:]))
