# The default cell after `drake-catch calibrate --out calibrated.yaml --stations 80 --seed 0`
# (64 of 80 stations seen): the camera's believed pose off by 1.0 cm, 0.10 deg instead of
# 2.1 cm, 0.80 deg. Only the camera's residual error is kept here, so every other value
# stays at the package's defaults.
camera:
  calibration_error:
    translation_m: [0.0014694204347741949, -0.0017803311398778554, 0.009779957269036466]
    rotation_deg: [0.015638948111310922, 0.10254843186072145, -0.08129525812561178]
