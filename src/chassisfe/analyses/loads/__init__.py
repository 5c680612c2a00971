"""Design loads (``chassisfe loads``): quasi-static states, the distilled manoeuvre instants,
the inertia-relief solves that check them, the envelope and ranking.
"""
