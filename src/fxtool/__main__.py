"""`python -m fxtool`: the command line."""
from .cli import entry

entry()
