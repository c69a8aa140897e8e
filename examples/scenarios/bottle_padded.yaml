# The bottle (models/bottle.sdf) in the padded cup (padded_basket.yaml): the cup that keeps
# its hard hit. No network was trained on the bottle: the Piglet-trained segmenter finds it
# (examples/results/localizer_comparison/localizer_comparison_bottle_piglet_networks.md), so `--localizer cnn_mask` uses
# the default models/cnn_mask_localizer.pt.
throw:
  object: bottle
robot:
  basket_mount:
    pad: memory_foam
    preload_n: 6.5
    damping_n_s_per_m: 16.0
