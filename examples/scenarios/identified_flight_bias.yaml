# Colour + EKF with the identified flight (identified_flight.yaml) and the camera's
# calibration error considered (issue 34): the believed pose is off the true one by a
# rigid error the filter does not estimate but carries in its covariance (Schmidt-Kalman),
# at the 1-sigma of the calibration errors of docs/sources.md ("Calibration errors and the
# mounting": 1-1.5 cm and 0.4-0.9 deg per sensor).
predictor:
  ekf:
    drag_per_m: 0.06184750270566433
    drag_prior_relative_std: 0.02
    process_acceleration_psd: 0.01
    drag_random_walk: 0.0
    camera_bias_rotation_std_deg: 0.7
    camera_bias_translation_std_m: 0.012
