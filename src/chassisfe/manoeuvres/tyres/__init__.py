"""The tyre models of the manoeuvres on wheels: the contract and the registry by name
(``models.py``), the contact forces they apply (``force.py``) and the spinning wheel bodies
(``wheels.py``).
"""
