"""The two inputs a team brings, for the deck_table example (README.md): ``frame.inp``, an
Abaqus deck of a small FSAE-style space frame in mm, and ``hardpoints.csv``, its suspension
table. chassisfe does not read this script; ``chassisfe new`` makes the rest of the folder:

    python examples/deck_table/make_inputs.py OUT
    chassisfe new OUT/deck_table --abaqus OUT/frame.inp --units mm --hardpoints OUT/hardpoints.csv

(without OUT it writes the two files next to itself). The car is not one of the bundled
ones: the origin is on the front axle line (x forward, so the rear of the car has x < 0),
the ground at z = 0 (SAE z down: the frame has z < 0), a 1550 mm wheelbase, 1240 / 1200 mm
tracks, 250 mm tyres, nine cross-sections, a mix of inch and metric tubes, one B32 element.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

# --- the frame: left-side nodes (x, y < 0, z), mirrored to the right ------------------------
# name: (x, y, z) mm; the cross-sections front to rear: front bulkhead FB, front suspension
# box F1 / F2, front hoop FH, cockpit CK, main hoop MH, rear suspension box R1 / R2, rear
# bulkhead RB.
LEFT = {
    "FB_L": (330, -160, -110), "FB_U": (330, -160, -390),
    "F1_L": (160, -180, -105), "F1_U": (160, -185, -375),
    "F2_L": (-110, -200, -100), "F2_U": (-110, -215, -385),
    "FH_B": (-380, -240, -90), "FH_M": (-380, -265, -345), "FH_T": (-380, -170, -640),
    "CK_B": (-760, -275, -70), "CK_M": (-760, -300, -340),
    "MH_B": (-1120, -285, -70), "MH_M": (-1120, -300, -340), "MH_S": (-1120, -250, -620),
    "MH_T": (-1120, -170, -1080),
    "R1_L": (-1400, -230, -110), "R1_U": (-1400, -230, -350),
    "R2_L": (-1690, -200, -115), "R2_U": (-1690, -200, -345),
    "RB_L": (-1930, -180, -120), "RB_U": (-1930, -180, -340),
}
CENTRE = {"F1_C": (160, 0, -105)}          # the front floor cross tube's middle
MIDSIDE = {"MH_TC": (-1120, 0, -1080)}     # the B32 main-hoop top tube's midside node

LOWER = ["FB_L", "F1_L", "F2_L", "FH_B", "CK_B", "MH_B", "R1_L", "R2_L", "RB_L"]
UPPER = ["FB_U", "F1_U", "F2_U", "FH_M", "CK_M", "MH_M", "R1_U", "R2_U", "RB_U"]

# ELSET -> (section: outer diameter x wall, mm; its tubes): a node name ending in ' is the
# right-hand mirror of the left one; every tube is mirrored too (a cross tube L-L' is its own
# mirror; a diagonal L-R' and its mirror L'-R cross without a node, as tubes cross in an X).
GROUPS = {
    "HOOPS": ((25.4, 2.4), [("FH_B", "FH_M"), ("FH_M", "FH_T"), ("FH_T", "FH_T'"),
                            ("MH_B", "MH_M"), ("MH_M", "MH_S"), ("MH_S", "MH_T"),
                            ("MH_S", "MH_S'")]),
    "SIDE_IMPACT": ((25.4, 1.65), [("FH_B", "CK_B"), ("CK_B", "MH_B"), ("FH_M", "CK_M"),
                                   ("CK_M", "MH_M"), ("FH_M", "CK_B")]),
    "BULKHEADS": ((25.0, 1.5), [("FB_L", "FB_U"), ("RB_L", "RB_U"), ("FB_L", "FB_L'"),
                                ("FB_U", "FB_U'"), ("RB_L", "RB_L'"), ("RB_U", "RB_U'"),
                                ("FB_L", "FB_U'"), ("RB_L", "RB_U'")]),
    "HOOP_BRACES": ((25.4, 1.65), [("FH_T", "F1_U"), ("MH_T", "R2_U")]),
    "FRONT_BOX": ((20.0, 1.2), [("FB_L", "F1_L"), ("F1_L", "F2_L"), ("F2_L", "FH_B"),
                                ("FB_U", "F1_U"), ("F1_U", "F2_U"), ("F2_U", "FH_M"),
                                ("F1_L", "F1_U"), ("F2_L", "F2_U"), ("FB_U", "F1_L"),
                                ("F1_U", "F2_L"), ("F2_U", "FH_B"), ("F1_L", "F1_C"),
                                ("F1_U", "F1_U'"), ("F2_L", "F2_L'"), ("F2_U", "F2_U'")]),
    "COCKPIT": ((19.05, 1.24), [("CK_B", "CK_M"), ("CK_M", "MH_B"), ("FH_B", "FH_B'"),
                                ("CK_B", "CK_B'"), ("MH_B", "MH_B'"), ("F2_L", "FH_B'"),
                                ("CK_B", "MH_B'")]),
    "REAR_BOX": ((20.0, 1.2), [("MH_B", "R1_L"), ("R1_L", "R2_L"), ("R2_L", "RB_L"),
                               ("MH_M", "R1_U"), ("R1_U", "R2_U"), ("R2_U", "RB_U"),
                               ("R1_L", "R1_U"), ("R2_L", "R2_U"), ("MH_M", "R1_L"),
                               ("R1_U", "R2_L"), ("R2_U", "RB_L"), ("R1_L", "R1_L'"),
                               ("R1_U", "R1_U'"), ("R2_L", "R2_L'"), ("R2_U", "R2_U'"),
                               ("R1_L", "R1_U'"), ("R1_L", "R2_L'")]),
}
MH_TOP = ((25.4, 2.4), ("MH_T", "MH_TC", "MH_T'"))    # one B32 element, its own ELSET


def _nodes():
    """Node number and coordinates, left side first, then the right, then the centre."""
    out = {}
    for name, p in LEFT.items():
        out[name] = p
    for name, (x, y, z) in LEFT.items():
        out[name + "'"] = (x, -y, z)
    out.update(CENTRE)
    out.update(MIDSIDE)
    return {name: (k, xyz) for k, (name, xyz) in enumerate(out.items(), start=1)}


def _mirror(name: str) -> str:
    if name in CENTRE or name in MIDSIDE:
        return name
    return name[:-1] if name.endswith("'") else name + "'"


def frame_deck() -> str:
    nodes = _nodes()
    lines = ["*HEADING", "deck_table: a small FSAE-style space frame in mm (N, tonne, MPa)",
             "** written by examples/deck_table/make_inputs.py", "*NODE"]
    lines += [f"{k}, {x:.1f}, {y:.1f}, {z:.1f}" for k, (x, y, z) in nodes.values()]
    element = 0
    sections = []
    for group, (section, tubes) in GROUPS.items():
        both = []
        for a, b in tubes:
            for tube in ((a, b), (_mirror(a), _mirror(b))):
                if not any(set(tube) == set(t) for t in both):
                    both.append(tube)
        lines.append(f"*ELEMENT, TYPE=B31, ELSET={group}")
        for a, b in both:
            element += 1
            lines.append(f"{element}, {nodes[a][0]}, {nodes[b][0]}")
        sections.append((group, section))
    element += 1
    a, mid, b = MH_TOP[1]
    lines += ["*ELEMENT, TYPE=B32, ELSET=MH_TOP", f"{element}, {nodes[a][0]}, {nodes[mid][0]}, "
              f"{nodes[b][0]}"]
    sections.append(("MH_TOP", MH_TOP[0]))
    for group, (od, wall) in sections:
        lines += [f"*BEAM SECTION, ELSET={group}, MATERIAL=CRMO, SECTION=PIPE",
                  f"{od / 2:.4f}, {wall:.4f}"]
    lines += ["*MATERIAL, NAME=CRMO", "*ELASTIC", "205000.0, 0.29", "*DENSITY", "7.85e-09"]
    return "\n".join(lines) + "\n"


# --- the hardpoint table ---------------------------------------------------------------------
# Front: pull rod from a bracket under the upper wishbone (88 % out, 18 mm below it) down to a
# rocker by the lower rail, its axis through a second point; the damper up to the side
# diagonal; positive caster; the tie rod's inner end at the height of zero bump steer.
# Rear: push rod from a bracket over the lower wishbone (85 % out, 25 mm above) up to a rocker
# by the upper rail (its axis left to new to infer), the damper across to the upper cross
# tube; the toe link in the upper wishbone's plane, its inner end on that wishbone's pivot
# axis (zero bump steer); a U-bar, its blade arms forward of its bearings, drop links to the
# rockers. Held: on frame nodes (front UCAF, LCAA; rear UCAF, LCAA), tied to a tube within
# max_offset_mm (front LCAF, rocker pivot, damper; rear UCAA, rocker pivot, damper, bar
# bearings), on a bracket to a named node (front UCAA, rear LCAF, rear toe link).
# Motion ratios (chassisfe kinematics): 0.70 front, 0.55 rear.
SETTINGS = [("front.rod_on", "upper_wishbone"), ("front.tyre_radius_mm", "250")]
ROWS = [
    ("front upper wishbone front pivot", (160.0, -185.0, -375.0), ""),
    ("front upper wishbone rear pivot", (-110.0, -232.0, -372.0), "F2_U"),
    ("front lower wishbone front pivot", (120.0, -193.0, -99.3), ""),
    ("front lower wishbone rear pivot", (-110.0, -200.0, -100.0), ""),
    ("front upper ball joint", (-5.0, -545.0, -395.0), ""),
    ("front lower ball joint", (15.0, -580.0, -125.0), ""),
    ("front wheel centre", (0.0, -620.0, -250.0), ""),
    ("front tie rod outboard", (-75.0, -560.0, -330.0), ""),
    ("front tie rod inboard", (-70.0, -205.0, -306.4), ""),
    ("front pull rod outboard", (16.2, -504.6, -374.4), ""),
    ("front pull rod inboard", (40.0, -173.4, -154.0), ""),
    ("front rocker pivot", (40.0, -195.0, -118.0), ""),
    ("front rocker axis", (90.0, -191.0, -120.0), ""),
    ("front damper rocker", (40.0, -138.0, -136.5), ""),
    ("front damper chassis", (38.5, -179.8, -251.3), ""),
    ("rear UCAF", (-1400.0, -230.0, -350.0), ""),
    ("rear UCAA", (-1660.0, -211.1, -339.5), ""),
    ("rear LCAF", (-1400.0, -245.0, -118.0), "R1_L"),
    ("rear LCAA", (-1690.0, -200.0, -115.0), ""),
    ("rear UBJ", (-1550.0, -535.0, -380.0), ""),
    ("rear LBJ", (-1550.0, -560.0, -125.0), ""),
    ("LR wheel centre", (-1550.0, -600.0, -250.0), ""),
    ("RR wheel centre", (-1550.0, 600.0, -250.0), ""),
    ("rear ground", (-1550.0, -605.0, 0.0), ""),
    ("rear toe link outboard", (-1640.0, -520.0, -375.4), ""),
    ("rear toe link inboard", (-1690.0, -208.9, -338.3), "R2_U"),
    ("rear push rod outboard", (-1549.3, -509.4, -148.7), ""),
    ("rear push rod inboard", (-1500.0, -203.6, -329.5), ""),
    ("rear rocker pivot", (-1500.0, -222.0, -365.0), ""),
    ("rear damper rocker", (-1500.0, -234.2, -296.0), ""),
    ("rear damper chassis", (-1690.0, -70.0, -330.0), ""),
    ("rear ARB link", (-1500.0, -253.5, -380.3), ""),
    ("rear ARB arm", (-1500.0, -257.0, -338.0), ""),
    ("rear ARB bearing", (-1586.0, -192.0, -338.0), ""),
]


def hardpoint_table() -> str:
    nodes = _nodes()
    out = ["# Hardpoints of the deck_table example (docs/hardpoints.md), mm, SAE axes: x forward",
           "# from the front axle line, y to the driver's right, z down from the ground.",
           "# front/rear rows are the left side, mirrored; LR/RR rows as given.",
           "# Written by make_inputs.py; attach names a frame node of frame.inp (N<k>).",
           "units,mm", "max_offset_mm,25"]
    out += [f"{key},{value}" for key, value in SETTINGS]
    out.append("name,x,y,z,attach")
    for name, (x, y, z), attach in ROWS:
        node = f"N{nodes[attach][0]}" if attach else ""
        out.append(f"{name},{x:.1f},{y:.1f},{z:.1f},{node}")
    return "\n".join(out) + "\n"


def main(argv: list[str]) -> None:
    out = Path(argv[0]) if argv else HERE
    out.mkdir(parents=True, exist_ok=True)
    (out / "frame.inp").write_text(frame_deck())
    (out / "hardpoints.csv").write_text(hardpoint_table())


if __name__ == "__main__":
    main(sys.argv[1:])
