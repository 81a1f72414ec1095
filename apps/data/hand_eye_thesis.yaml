# parallax hand-eye pose: the sensor frame in the flange frame (docs/calibration.md).
# The thesis's (4.1): {S} at the DENSO's flange origin, R = [[0, -1, 0], [-1, 0, 0], [0, 0, -1]].
flange_T_sensor:
  rotation: [0, -1, 0, -1, 0, 0, 0, 0, -1]  # row-major
  translation: [0, 0, 0]                    # [m]
