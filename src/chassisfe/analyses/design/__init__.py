"""Sizing and optimisation (``chassisfe optimise``): responses and sensitivities, the optimiser,
the discrete repair, the equivalent-static-loads loop, the Pareto front.
"""
