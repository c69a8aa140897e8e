# The tennis ball thrown, everything else the default: the Piglet-trained networks see it
# (examples/results/localizer_comparison/localizer_comparison_tennis_ball_piglet_networks.json).
throw:
  object: tennis_ball
