# The lab after both of its procedures: the camera calibrated against 80 surveyed
# stations (`drake-catch calibrate --out calibrated.yaml --stations 80 --seed 0`: 1.0 cm,
# 0.10 deg off, from 2.1 cm, 0.80 deg), then Piglet's flight identified through it
# (`drake-catch identify-flight --scenario calibrated.yaml --out lab.yaml --throws 40
# --seed 1000`: k = 0.0594 1/m +- 0.0012, the model's 0.0600; the same 2 % prior,
# 0.01 m/s^2/sqrt(Hz) and no random walk). Only those keys are kept here.
camera:
  calibration_error:
    translation_m: [0.0014694204347741949, -0.0017803311398778554, 0.009779957269036466]
    rotation_deg: [0.015638948111310922, 0.10254843186072145, -0.08129525812561178]
predictor:
  ekf:
    drag_per_m: 0.059444239931399814
    drag_prior_relative_std: 0.02
    process_acceleration_psd: 0.01
    drag_random_walk: 0.0
