# bottle_padded.yaml (the bottle, the padded cup) with our long-window CNN predictor
# retrained on bottle tracks (models/cnn_predictor_long_bottle.md; 30 track points).
throw:
  object: bottle
predictor:
  cnn_weights: models/cnn_predictor_long_bottle.pt
  cnn_window: 30
robot:
  basket_mount:
    pad: memory_foam
    preload_n: 6.5
    damping_n_s_per_m: 16.0
