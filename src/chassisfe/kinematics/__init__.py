"""Rigid-link kinematics of a suspension corner (wheel and rack travel in; spring travel, motion
ratio, camber, toe, caster out; thesis 4.1) and the steering calibration (6.2.1): pure geometry
of the parsed suspension, used by ``chassisfe kinematics`` and by the turns for their rack travel.
"""
