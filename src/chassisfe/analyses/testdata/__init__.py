"""Test data (``chassisfe correlate``, ``chassisfe coupons``): logged signals and their
processing, recreations of a logged run, correlation, calibration, strain gauges, coupons.
"""
