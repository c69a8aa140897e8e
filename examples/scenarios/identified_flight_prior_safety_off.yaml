# identified_flight_prior.yaml with Franka's safety layer off, for experiments: every
# violation is recorded, and a throw with one would have ended as a reflex with the layer on.
predictor:
  ekf:
    drag_per_m: 0.06184750270566433
    drag_prior_relative_std: 0.02
    process_acceleration_psd: 0.01
    drag_random_walk: 0.0
    crossing_prior_mean_xy_m: [-0.02618185975286682, 0.29435034699555623]
    crossing_prior_std_xy_m: [0.09409026654647819, 0.10114870633695647]
judge:
  robot_safety: false
