# The foam ball thrown, everything else the default: the Piglet-trained networks see it
# (examples/results/localizer_comparison/localizer_comparison_foam_ball_piglet_networks.json).
throw:
  object: foam_ball
