"""Shared test fixtures: headless plotting."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
