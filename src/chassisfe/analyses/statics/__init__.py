"""Static studies of the chassis and its suspension: the twist distribution (thesis 4.2), the
suspension's actuation (4.1), the axles' roll stiffness, the occupants' mass check.
"""
