# identified_flight_bias_safety_off.yaml with the publish thresholds scaled to the
# considered filter's sigma (issue 34, tuning block only): its published sigma is about
# 1.9 times the plain identified filter's at the same time before the crossing
# (docs/oracle-gap.md, the two NEES tables), so 10 cm -> 19 cm and 20 cm -> 38 cm.
predictor:
  ekf:
    drag_per_m: 0.06184750270566433
    drag_prior_relative_std: 0.02
    process_acceleration_psd: 0.01
    drag_random_walk: 0.0
    camera_bias_rotation_std_deg: 0.7
    camera_bias_translation_std_m: 0.012
    publish_intercept_std_m: 0.19
    deadline_max_std_m: 0.38
judge:
  robot_safety: false
