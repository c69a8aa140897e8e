# bottle_padded.yaml (the bottle, the padded cup; the Piglet-trained segmenter finds it)
# with the paper's CNN predictor retrained on bottle tracks (models/cnn_predictor_bottle.md):
# the Piglet-trained one learnt Piglet's flight. With `--pipeline cnn_mask+cnn` the
# localiser is the Piglet-trained segmenter, which generalises to the bottle
# (examples/results/localizer_comparison/localizer_comparison_bottle_piglet_networks.md).
throw:
  object: bottle
predictor:
  cnn_weights: models/cnn_predictor_bottle.pt
robot:
  basket_mount:
    pad: memory_foam
    preload_n: 6.5
    damping_n_s_per_m: 16.0
