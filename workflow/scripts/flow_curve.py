"""The transition locator, now python/dysmal/analysis.py (the package's analysis, written once);
this module keeps the scripts' imports (from flow_curve import transition, MIN_RISE, ...)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dysmal.analysis import (MIN_RISE, _f, alternation, by_order, by_slope, d_holds,  # noqa: E402,F401
                             interp_loglog, spread, transition)
