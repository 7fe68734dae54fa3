"""pytest set-up shared by every test folder; helpers live in helpers.py."""
import sys

from helpers import REPO

sys.path.insert(0, str(REPO / "benchmarks"))  # benchmarks/synth.py generates large effects for scaling tests
