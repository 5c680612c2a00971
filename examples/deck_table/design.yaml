# Written by chassisfe new: the design of chassisfe optimise (docs/optimisation.md)
# to EDIT. One gauge per line group and tube size, from the common 4130 stock
# sizes and the frame's own; each group held to the largest Formula SAE F.3.4.1
# size its tubes meet now (state the classes the rules give your primary
# structure); targets: the frame's twist stiffness and torsion frequency as
# written, every reserve factor >= 1.
catalogue:
  units: mm
  sizes:
  - [12.7, 0.889]
  - [15.875, 0.889]
  - [19.05, 0.889]
  - [15.875, 1.2446]
  - [22.225, 0.889]
  - [25.4, 0.889]
  - [19.05, 1.24]
  - [19.05, 1.2446]
  - [20.0, 1.2]
  - [22.225, 1.2446]
  - [19.05, 1.651]
  - [25.4, 1.2446]
  - [22.225, 1.651]
  - [28.575, 1.2446]
  - [25.0, 1.5]
  - [31.75, 1.2446]
  - [25.4, 1.65]
  - [25.4, 1.651]
  - [28.575, 1.651]
  - [25.4, 2.1082]
  - [31.75, 1.651]
  - [25.4, 2.4]
  - [25.4, 2.413]
rules:
  units: mm
  sizes:
    A: {od: 25.0, wall: 2.0, area: 173.0, inertia: 11320.0}
    B: {od: 25.0, wall: 1.2, area: 114.0, inertia: 8509.0}
    C: {od: 25.0, wall: 1.2, area: 91.0, inertia: 6695.0}
groups:
  BULKHEADS: {rule: C}
  COCKPIT: {}
  FRONT_BOX: {}
  HOOPS: {rule: A}
  HOOP_BRACES: {rule: B}
  MH_TOP: {rule: A}
  REAR_BOX: {}
  SIDE_IMPACT: {rule: B}
targets:
  twist_stiffness: {fraction_of_initial: 1.0}
  torsion_frequency: {fraction_of_initial: 1.0}
  strength: {safety_factor: 1.0, ks_rho: 100}
analysis: {elements_per_member: 1, twist_force_n: 600, effective_length: 1.0}
