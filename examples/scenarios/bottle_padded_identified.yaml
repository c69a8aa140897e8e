# The bottle in the padded cup (bottle_padded.yaml) with its flight model measured first,
# as a lab measures its object: `drake-catch identify-flight --scenario
# examples/scenarios/bottle_padded.yaml --out identified.yaml --throws 40 --seed 1000`
# (tuning block; colour filter and radar). The drag k = 0.0400 1/m +- 0.0056, against the
# 0.0242 of its drag averaged over attitudes drawn uniformly (scenario/objects.py; spinning
# at 0-20 rad/s leaves that average at 0.0241-0.0246), so the attitudes its flights pass
# through are not uniform, and the cross-flow force of a tilted body also pushes across
# the path, which no drag constant holds (which of the two raises k was not isolated);
# the throws' own fits spread by 0.033. The likelihood of the
# EKF's innovations is highest with 1 m/s^2/sqrt(Hz) of white-noise acceleration (Piglet:
# 0.01), a 2 % prior on k and no random walk of k (of a grid of 84). Only those keys are
# kept here.
throw:
  object: bottle
robot:
  basket_mount:
    pad: memory_foam
    preload_n: 6.5
    damping_n_s_per_m: 16.0
predictor:
  ekf:
    drag_per_m: 0.04003806685397229
    drag_prior_relative_std: 0.02
    process_acceleration_psd: 1.0
    drag_random_walk: 0.0
