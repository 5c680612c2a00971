# A second example vehicle (README.md): a push-rod car with a front anti-roll bar, its frame an
# Abaqus deck in mm, its suspension a hardpoint table with one side given and mirrored.
name: pushrod_arb
description: FSAE space frame (Abaqus deck, mm) on push/pull-rod double wishbones, front U-bar
units: mm                 # frame.inp's units (N, tonne, MPa) and every coordinate below
abaqus: frame.inp         # *NODE, *ELEMENT B31, *BEAM SECTION PIPE, *MATERIAL: node k is N<k>
stations:                 # twist stations, front to rear: bottom-rail node pairs of frame.inp
  - {name: FB, left: N1, right: N2}
  - {name: FLCAF, left: N6, right: N7}
  - {name: FLCAA, left: N20, right: N21}
  - {name: FH, left: N24, right: N25}
  - {name: COCKPIT, left: N34, right: N35}
  - {name: MH, left: N38, right: N39}
  - {name: RLCAF, left: N50, right: N51}
  - {name: RB, left: N64, right: N65}
corners:                  # wheel centres and the twist's rigid-spider pickups
  LF: {wheel_centre: [1803.4, -609.6, -254.0], pickups: [N8, N22, N6, N20, N18]}
  RF: {wheel_centre: [1803.4, 609.6, -254.0], pickups: [N9, N23, N7, N21, N19]}
  LR: {wheel_centre: [203.2, -596.9, -254.0], pickups: [N52, N62, N50, N60, N58]}
  RR: {wheel_centre: [203.2, 596.9, -254.0], pickups: [N53, N63, N51, N61, N59]}
suspension: suspension.yaml
tyres: tyres.yaml         # the slip tyre: the fsae2012 example's set (254 mm tyres, the same radius)
allowables:               # frame.inp's *MATERIAL gives no strengths: the rules' steel (F.3.4.2)
  STEEL4130: {yield_mpa: 305, welded_yield_mpa: 180, ultimate_mpa: 365, welded_ultimate_mpa: 300,
              source: "Formula SAE Rules 2021, F.3.4.2 (any steel)"}
