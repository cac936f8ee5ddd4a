"""``python -m armtraj``: the command line (see :mod:`armtraj.cli`)."""

from armtraj.cli import run

run()
