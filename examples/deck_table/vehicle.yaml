# Written by chassisfe new: a starting point to edit (docs/vehicle-format.md,
# docs/own-car.md). Stations derived: cross-sections: left/right mirror pairs of nodes closer in x than 1/16 of the frame's length are one; each one's lowest pair (the end ones' end pair); corners on the two frontmost and two rearmost cross-sections, wheel centres at y = -+0.6 m;
# corners from the hardpoint table.
# allowables.CRMO: the FSAE rules' steel (F.3.4.2, 305 MPa yield, 180 MPa welded): EDIT with your tubes' own
name: deck_table
description: 'EDIT: a starting folder written by chassisfe new'
units: mm
abaqus: frame.inp
stations:
- name: front bulkhead
  left: N1
  right: N22
- name: S2 x160
  left: N3
  right: N24
- name: S3 x-110
  left: N5
  right: N26
- name: front hoop
  left: N7
  right: N28
- name: S5 x-760
  left: N10
  right: N31
- name: main hoop
  left: N12
  right: N33
- name: S7 x-1400
  left: N16
  right: N37
- name: S8 x-1690
  left: N18
  right: N39
- name: rear bulkhead
  left: N20
  right: N41
corners:
  LF:
    wheel_centre:
    - 0.0
    - -620.0
    - -250.0
    pickups:
    - N4
    - N5
    - N6
    - N3
  RF:
    wheel_centre:
    - 0.0
    - 620.0
    - -250.0
    pickups:
    - N25
    - N26
    - N27
    - N24
  LR:
    wheel_centre:
    - -1550.0
    - -600.0
    - -250.0
    pickups:
    - N17
    - N18
    - N19
    - N16
  RR:
    wheel_centre:
    - -1550.0
    - 600.0
    - -250.0
    pickups:
    - N38
    - N39
    - N40
    - N37
suspension: suspension.yaml
tyres: tyres.yaml
allowables:
  CRMO:
    yield_mpa: 305.0
    welded_yield_mpa: 180.0
    ultimate_mpa: 365.0
    welded_ultimate_mpa: 300.0
    source: 'Formula SAE Rules 2021, F.3.4.2 (any steel): written by chassisfe new,
      EDIT with your tubes'' own'
