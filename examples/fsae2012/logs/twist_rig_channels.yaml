# Channel map of the SYNTHETIC twist-rig log beside it (twist_rig_synthetic.csv, made by
# make_twist_log.py from a chassisfe run: no real car was measured). docs/testdata.md.
#   chassisfe correlate examples/fsae2012 --log examples/fsae2012/logs/twist_rig_synthetic.csv \
#       --map examples/fsae2012/logs/twist_rig_channels.yaml \
#       --fit tube_stiffness:FRONT_FLOOR --out out/correlate-twist
test: {kind: twist, support: spider}            # Table 4.1's rig: rear wheel centres fixed
processing: {rate_hz: 50, cutoff_hz: 5, order: 4}
tolerance: {nrmse: 0.05, r2: 0.98}              # every channel's pass/fail
channels:
  Load Cell:    {quantity: twist_load}        # N; the recreated twist's input, so it matches
  SG Floor Top: {quantity: strain, member: [FLCAA1, FLOOR2], position: 0.5,
                 facing: [0, 0, -1], gauge_factor: 2.1}
  SG Floor 90:  {quantity: strain, member: [FLOOR2, FLCAA1], position: 0.4, angle_deg: 90,
                 gauge_factor: 2.1}
  SG Rear Top:  {quantity: strain, member: [MH1, RLCAF1], position: 0.5, facing: [0, 0, -1],
                 gauge_factor: 2.1}
  SG Rear 45:   {quantity: strain, member: [MH1, RLCAF1], position: 0.3, angle_deg: 60,
                 direction: "+45", gauge_factor: 2.1}
# not mapped, so not read (the correlation lists them): Rig Temp (C), Bridge Excitation (V),
# Actuator Pos (mm), Sample Count (#)
