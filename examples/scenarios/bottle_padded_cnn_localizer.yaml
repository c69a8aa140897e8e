# bottle_padded.yaml (the bottle, the padded cup) with both of the paper's networks
# retrained for the bottle: the CNN localiser (models/cnn_localizer_bottle.md) and the CNN
# predictor (models/cnn_predictor_bottle.md), for the paper's learned pipeline `cnn+cnn`.
throw:
  object: bottle
perception:
  cnn_weights: models/cnn_localizer_bottle.pt
predictor:
  cnn_weights: models/cnn_predictor_bottle.pt
robot:
  basket_mount:
    pad: memory_foam
    preload_n: 6.5
    damping_n_s_per_m: 16.0
