"""Strength under the load cases (``chassisfe strength``): tubes, panels, the rows of its table.
"""
