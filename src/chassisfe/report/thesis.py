"""The thesis's published results the report puts beside ours (values copied from its tables,
each with its table number; the thesis's Abaqus models, 2012 FSAE chassis).

Variant keys are the example's variant names; kind keys those of ``fe/classify.py``
(``torsion`` is the thesis's "twisting").
"""

from __future__ import annotations

#: Table 5.6 (free-free chassis; Base and Rigid also in Table 5.2): mass (kg) and the first
#: twisting, lateral bending and bending frequencies (Hz); None where the thesis gives N/A
FREE_FREE = {
    "base": {"mass_kg": 25.6, "torsion": 53.0, "lateral_bending": 80.0, "bending": 84.7},
    "rigid": {"mass_kg": 25.6, "torsion": 167.3, "lateral_bending": 251.7, "bending": 262.6},
    "c2012": {"mass_kg": 29.7, "torsion": 55.1, "lateral_bending": 109.3, "bending": 84.2},
    "attached": {"mass_kg": 26.0, "torsion": 75.0, "lateral_bending": None, "bending": 115.6},
    "semimonocoque": {"mass_kg": 26.7, "torsion": 81.2, "lateral_bending": 120.5,
                      "bending": 115.8},
}
FREE_FREE_SOURCE = {"base": "Tables 5.2, 5.6", "rigid": "Tables 5.2, 5.6"}

#: Table 5.7 (the chassis on its suspension, ground pinned, no driver or engine; Base and
#: Rigid also in Table 5.4): the first heave, pitch, roll, twisting, lateral bending and
#: bending frequencies (Hz)
ON_SUSPENSION = {
    "base": {"heave": 6.6, "pitch": 9.2, "roll": 12.8, "torsion": 52.0,
             "lateral_bending": 39.3, "bending": 80.2},
    "rigid": {"heave": 6.7, "pitch": 9.3, "roll": 13.1, "torsion": 148.0,
              "lateral_bending": 117.2, "bending": 243.6},
    "c2012": {"heave": 6.4, "pitch": 9.1, "roll": 12.7, "torsion": 50.2,
              "lateral_bending": 63.6, "bending": 107.4},
    "attached": {"heave": 6.3, "pitch": 9.1, "roll": 12.7, "torsion": 70.3,
                 "lateral_bending": 62.9, "bending": 99.6},
    "semimonocoque": {"heave": 6.5, "pitch": 9.3, "roll": 12.9, "torsion": 70.4,
                      "lateral_bending": 62.1, "bending": 96.1},
}
ON_SUSPENSION_SOURCE = {"base": "Tables 5.4, 5.7", "rigid": "Tables 5.4, 5.7"}


def source(table: dict, variant: str, default: str) -> str:
    """The table(s) a variant's reference values come from."""
    return table.get(variant, default)


#: Table 6.4, the gravity check (Base model without driver or engine): the z reaction at each
#: ground node (N), by Eqs. 6.2/6.3 ("calculated") and in Abaqus
GRAVITY = {
    "LF": {"calculated": 146.10, "abaqus": 145.98},
    "RF": {"calculated": 146.10, "abaqus": 146.41},
    "LR": {"calculated": 131.66, "abaqus": 131.36},
    "RR": {"calculated": 131.66, "abaqus": 131.78},
}

#: the thesis's g (9810 mm/s^2, its Abaqus models' gravity): its weights' masses
THESIS_GRAVITY = 9.81
#: the total weight and mass of Table 6.4's model (its four calculated loads)
GRAVITY_WEIGHT_N = sum(v["calculated"] for v in GRAVITY.values())
GRAVITY_MASS_KG = GRAVITY_WEIGHT_N / THESIS_GRAVITY

#: the twist distributions (4.3, 4.4): Figs. 4.5 and 4.6 (Base and Rigid at 50 and 600 N) and
#: 4.8 and 4.9 (all five models) are published as plots only; the thesis's text gives no
#: angle to draw beside ours, and no single stiffness (4.3: "A single number was not given
#: for a global stiffness of the chassis because a single number does not accurately describe
#: the stiffness of the structure"). What the text does say, to read ours against: the Rigid
#: model "maintains almost zero change in angle of twist from front to rear" (4.3); the rear,
#: with no composite, "was similar for all models" and the gains begin "between MH and
#: FLCAA" (4.4); Attached and Semi-monocoque "almost identical" (4.4).
TWIST_FIGURES = "Figs. 4.5, 4.6 (Base, Rigid), 4.8, 4.9 (all models), at 50 and 600 N"
TWIST_VALUES: dict = {}          # none given in the text
TWIST_NOTE = ("The thesis publishes its twist distributions (Figs. 4.5, 4.6, 4.8, 4.9) as "
              "plots only: its text gives no angles to draw beside ours and no single "
              "stiffness (4.3: \"a single number does not accurately describe the stiffness "
              "of the structure\"). Its text says the Rigid model keeps \"almost zero change "
              "in angle of twist from front to rear\" (4.3), the rear is \"similar for all "
              "models\" and the composite models gain from MH forward (4.4). Its supports: "
              "the suspension, without the tyre springs, rear wheel centres fixed, +-Fz at "
              "the front wheel centres (Table 4.1): our 'connectors' model.")

#: the support each twist model stands on, as printed beside its stiffness
SUPPORTS = {"connectors": "through the suspension (connectors, Table 4.1 as the thesis)",
            "spider": "on rigid spiders (Riley)"}
SUPPORTS_SHORT = {"connectors": "through the suspension", "spider": "on rigid spiders"}


def support(suspension: str, short: bool = False) -> str:
    """The words for a twist model's supports (``connectors``, ``spider``)."""
    table = SUPPORTS_SHORT if short else SUPPORTS
    return table.get(suspension, suspension)
