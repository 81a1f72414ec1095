# parallax hand-eye pose: the sensor frame in the flange frame (docs/calibration.md).
# The stereo rig 5 cm beyond the tool flange, its axes the flange's.
flange_T_sensor:
  rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1]  # row-major
  translation: [0, 0, 0.05]              # [m]
