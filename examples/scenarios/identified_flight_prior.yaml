# identified_flight.yaml and where the lab's throws cross the plane, both measured through
# the default sensors from the same tuning throws: `drake-catch identify-flight --out
# identified.yaml --throws 40 --seed 1000 --crossing-prior`. The flight model is
# identified_flight.yaml's; each throw's whole-track EKF estimate pooled gives the prior
# over crossings, mean X, Y = -0.026, 0.294 m with a 1-sigma of 9.4 and 10.1 cm (the
# thrower's 10 / 8 cm aim scatter and the release's). Only the filter's keys are kept.
predictor:
  ekf:
    drag_per_m: 0.06184750270566433
    drag_prior_relative_std: 0.02
    process_acceleration_psd: 0.01
    drag_random_walk: 0.0
    crossing_prior_mean_xy_m: [-0.02618185975286682, 0.29435034699555623]
    crossing_prior_std_xy_m: [0.09409026654647819, 0.10114870633695647]
