# The bottle thrown, everything else the default: the Piglet-trained networks see it
# (examples/results/localizer_comparison/localizer_comparison_bottle_piglet_networks.json).
throw:
  object: bottle
