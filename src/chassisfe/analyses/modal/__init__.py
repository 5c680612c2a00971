"""Natural frequencies: the chassis free-free (thesis 5.1.2), on its suspension (5.1.3), and a
sandwich panel against its layup (2.2).
"""
