# Piglet's flight model measured through the default sensors, as a lab measures its toy:
# `drake-catch identify-flight --out identified.yaml --throws 40 --seed 1000` (tuning
# block). The drag k = 0.0618 1/m +- 0.0012 (the model's 0.0600: the camera's 0.8 deg
# calibration error biases it by 3 %); the likelihood of the EKF's innovations is
# highest with a 2 % prior on k, 0.01 m/s^2/sqrt(Hz) of white-noise acceleration and no
# random walk of k (of a grid of 60). Only those keys are kept here.
predictor:
  ekf:
    drag_per_m: 0.06184750270566433
    drag_prior_relative_std: 0.02
    process_acceleration_psd: 0.01
    drag_random_walk: 0.0
