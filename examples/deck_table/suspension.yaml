# Written by chassisfe new. EDIT the springs, tyres, masses, camber, the rack's
# mounts (the frame nodes nearest the front tie rods' inner ends) and the sections.
# The layout: stated in the hardpoint table (docs/hardpoints.md) or inferred here:
#   front.rod_on upper_wishbone: stated in the table (line 7)
#   front.tyre_radius_mm 250.0: stated in the table (line 8)
#   front.rod pull: its inboard end lies below its outboard end
#   rear.rod_on lower_wishbone: PULLROD_UPRIGHT lies 25.0 mm from the lower_wishbone (upright 47.5, upper_wishbone 226.8 mm)
#   rear.rod push: its inboard end lies above its outboard end
#   rear.rocker_axis [1.0, 0.0, 0.0]: the normal of the rocker's plane (pivot, rod end, spring end), left side
#   rear.anti_roll_bar.links_to rocker: ARB_LINK lies 0.0 mm from the rocker (lower_wishbone 262.6, upper_wishbone 30.6 mm)
#   rear.tyre_radius_mm 250.0: the wheel centre's height over GROUND
hardpoints: hardpoints.csv
axles:
  front:
    spring:
      stiffness_n_per_mm: 30.0
      damping_ns_per_mm: 2.0
      travel_mm: 25.0
    tyre:
      stiffness_n_per_mm: 120.0
      damping_ns_per_mm: 0.1
    upright_mass_kg: 1.2
    wheel_mass_kg: 7.0
    camber_deg: 0.0
    layout:
      rod: pull
  rear:
    spring:
      stiffness_n_per_mm: 30.0
      damping_ns_per_mm: 2.0
      travel_mm: 25.0
    tyre:
      stiffness_n_per_mm: 120.0
      damping_ns_per_mm: 0.1
      radius_mm: 250.0
    upright_mass_kg: 1.2
    wheel_mass_kg: 7.0
    camber_deg: 0.0
    layout:
      rod_on: lower_wishbone
      rod: push
      rocker_axis:
      - 1.0
      - 0.0
      - 0.0
    anti_roll_bar:
      type: U
      rate_nm_per_deg: 3.0
      links_to: rocker
members:
  control_arm: '625035'
  pull_rod: '625049'
  tie_rod: '500049'
  bell_crank:
    shape: rectangle
    width_mm: 25.4
    height_mm: 6.35
    material: aluminium
    mass_kg: 0.25
  rack: '1000095'
rack:
  stiffness_n_per_mm: 10.0
  travel_mm: 76.2
  mounts:
  - N6
  - N27
