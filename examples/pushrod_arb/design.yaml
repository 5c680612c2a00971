# Design variables of chassisfe optimise (docs/optimisation.md) for this car, as chassisfe new
# writes them (io/starter_design.py): one gauge per ELSET of frame.inp, from the common
# 4130 stock sizes and the frame's own; each held to the largest Formula SAE F.3.4.1
# size its tubes meet now (the fsae2012 example's hand-made rules but FB_BRACE: C);
# targets: the frame's twist stiffness and torsion frequency, every reserve factor >= 1.
catalogue:
  units: mm
  sizes:
  - [12.7, 0.889]
  - [15.875, 0.889]
  - [19.05, 0.889]
  - [15.875, 1.2446]
  - [22.225, 0.889]
  - [25.4, 0.889]
  - [19.05, 1.2446]
  - [22.225, 1.2446]
  - [19.05, 1.651]
  - [25.4, 1.2446]
  - [22.225, 1.651]
  - [28.575, 1.2446]
  - [31.75, 1.2446]
  - [25.4, 1.651]
  - [28.575, 1.651]
  - [25.4, 2.1082]
  - [31.75, 1.651]
  - [25.4, 2.413]
rules:
  units: mm
  sizes:
    A: {od: 25.0, wall: 2.0, area: 173.0, inertia: 11320.0}
    B: {od: 25.0, wall: 1.2, area: 114.0, inertia: 8509.0}
    C: {od: 25.0, wall: 1.2, area: 91.0, inertia: 6695.0}
groups:
  FBHS_DIAG_1000049: {rule: C}
  FBHS_LOWER_1000049: {rule: C}
  FBHS_UPPER_1000049: {rule: C}
  FB_1000065: {rule: B}
  FB_BRACE_1000049: {rule: C}
  FH_1000095: {rule: A}
  FH_BRACE_1000065: {rule: B}
  FIREWALL_625035: {}
  FLOOR_DRIVER_625035: {}
  FRONT_FLOOR_625035: {}
  FRONT_SIDE_625035: {}
  FRONT_TOP_625035: {}
  MHBS_1000049: {rule: C}
  MH_1000095: {rule: A}
  MH_BRACE_1000065: {rule: B}
  MH_SHOULDER_1000095: {rule: A}
  RB_750035: {}
  REAR_FLOOR_625035: {}
  REAR_SIDE_625035: {}
  REAR_SIDE_750035: {}
  REAR_TOP_625035: {}
  SIM_DIAG_1000065: {rule: B}
  SIM_LOWER_1000065: {rule: B}
  SIM_UPPER_1000065: {rule: B}
targets:
  twist_stiffness: {fraction_of_initial: 1.0}
  torsion_frequency: {fraction_of_initial: 1.0}
  strength: {safety_factor: 1.0, ks_rho: 100}
analysis: {elements_per_member: 1, twist_force_n: 600, effective_length: 1.0}
