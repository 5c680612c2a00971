"""matplotlib's pyplot for the writers of report/, on the Agg backend (files only, no
display).

Every module of the package that draws with pyplot takes it from here (``from .mpl import
plt``; tests/test_startup.py checks that no other imports it), so the backend is chosen
before pyplot is first imported, and only when a writer is: neither ``import chassisfe`` nor
the command line's start-up imports matplotlib. A program that imported pyplot before (a
notebook, with its own backend) keeps its backend and its figures.
"""

from __future__ import annotations

import sys

import matplotlib

if "matplotlib.pyplot" not in sys.modules:
    matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

__all__ = ["plt"]
