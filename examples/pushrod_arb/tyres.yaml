# The slip tyre's Magic Formula set (docs/tyres-and-masses.md): Pacejka's reference
# 205/60R15 91V (Tire and Vehicle Dynamics, 3rd ed., Appendix 3, Table A3.1; ISO signs),
# moved to an FSAE corner load by its own nominal-load scaling LFZO = 600 N / 4000 N (Sec. 4.3.2:
# the load dependence is in dF_z = (F_z - F_z0') / F_z0'), made symmetric (one set on all four
# wheels), with r0 the example's wheel radius. No FSAE-size set is public (the FSAE TTC data
# are for members only): put your own fit here.
name: 205/60R15 91V (Pacejka Table A3.1) at 600 N
source: H. B. Pacejka, Tire and Vehicle Dynamics, Appendix 3, Table A3.1
FNOMIN: 4000.0            # N
UNLOADED_RADIUS: 0.254    # m, the wheel radius of suspension.yaml
symmetric: true
scaling:
  LFZO: 0.15              # 600 N / 4000 N
coefficients:
  PCX1: 1.685
  PDX1: 1.21
  PDX2: -0.037
  PEX1: 0.344
  PEX2: 0.095
  PEX3: -0.02
  PEX4: 0.0
  PKX1: 21.51
  PKX2: -0.163
  PKX3: 0.245
  PHX1: -0.002
  PHX2: 0.002
  PVX1: 0.0
  PVX2: 0.0
  RBX1: 12.35
  RBX2: -10.77
  RCX1: 1.092
  RHX1: 0.007
  PCY1: 1.193
  PDY1: -0.99
  PDY2: 0.145
  PDY3: -11.23
  PEY1: -1.003
  PEY2: -0.537
  PEY3: -0.083
  PEY4: -4.787
  PKY1: -14.95
  PKY2: 2.13
  PKY3: -0.028
  PKY4: 2.0
  PKY6: -0.92
  PKY7: -0.24
  PHY1: 0.003
  PHY2: -0.001
  PVY1: 0.045
  PVY2: -0.024
  PVY3: -0.532
  PVY4: 0.039
  RBY1: 6.461
  RBY2: 4.196
  RBY3: -0.015
  RCY1: 1.081
  RHY1: 0.009
  RVY1: 0.053
  RVY2: -0.073
  RVY3: 0.517
  RVY4: 35.44
  RVY5: 1.9
  RVY6: -10.71
  QBZ1: 8.964
  QBZ2: -1.106
  QBZ3: -0.842
  QBZ5: -0.227
  QBZ9: 18.47
  QCZ1: 1.18
  QDZ1: 0.1
  QDZ2: -0.001
  QDZ3: 0.007
  QDZ4: 13.05
  QDZ6: -0.008
  QDZ8: -0.296
  QDZ9: -0.009
  QEZ1: -1.609
  QEZ2: -0.359
  QEZ4: 0.174
  QEZ5: -0.896
  QHZ1: 0.007
  QHZ2: -0.002
  QHZ3: 0.147
  QHZ4: 0.004
  SSZ1: 0.043
  SSZ2: 0.001
  SSZ3: 0.731
  SSZ4: -0.238
