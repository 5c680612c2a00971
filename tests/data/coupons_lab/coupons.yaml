# Lab exports as a coupon folder (made-up values of a linear lamina: E1 135 GPa, nu12 0.30,
# E2 9 GPa, G12 5 GPa), one specimen per test, so no spread is reported (n = 1).
material: T700-lab-exports
source: "made-up exports for the reader's tests"
assumed: {nu23: 0.45, rho_kg_m3: 1550}
specimens:
  - {file: t0-1_bluehill.csv, test: tension_0, width_mm: 15.0, thickness_mm: 1.0}
  - {file: t90-1_lab.csv, test: tension_90, width_mm: 25.0, thickness_mm: 2.0,
     columns: {load: Kraft, axial: Dehnung axial, transverse: Dehnung quer}}
  - {file: s45-1_lab.csv, test: shear_pm45, width_mm: 25.0, thickness_mm: 2.0}
