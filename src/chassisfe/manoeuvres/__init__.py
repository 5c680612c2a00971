"""Manoeuvres on the multibody vehicle (``mbd/``): the contract (``contract.py``), the runner
(``runner.py``), the standard records and histories, the gravity settle and the drivers, each
manoeuvre as one module, the registry of them by name (``registry.py``), and the tyre models
(``tyres/``), each usable by every manoeuvre on wheels (docs/architecture.md).
"""
