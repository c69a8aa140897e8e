# identified_flight_bias.yaml with Franka's safety layer off, for experiments: every
# violation is recorded, and a throw with one would have ended as a reflex with the layer
# on.
predictor:
  ekf:
    drag_per_m: 0.06184750270566433
    drag_prior_relative_std: 0.02
    process_acceleration_psd: 0.01
    drag_random_walk: 0.0
    camera_bias_rotation_std_deg: 0.7
    camera_bias_translation_std_m: 0.012
judge:
  robot_safety: false
