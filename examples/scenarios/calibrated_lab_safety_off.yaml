# calibrated_lab.yaml with Franka's safety layer off, for experiments.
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
judge:
  robot_safety: false
