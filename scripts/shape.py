"""The second-moment ellipse of a bubble's outline, now python/dysmal/analysis.py's ellipse_of (the
package's analysis, written once); this module keeps the scripts' imports."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from dysmal.analysis import ellipse_of  # noqa: E402,F401
