# tennis_ball_padded.yaml (the tennis ball, its segmenter, the padded cup) with both of the
# paper's networks retrained for the tennis ball: the CNN localiser
# (models/cnn_localizer_tennis_ball.md) and the CNN predictor
# (models/cnn_predictor_tennis_ball.md), for the paper's learned pipeline `cnn+cnn`.
throw:
  object: tennis_ball
perception:
  cnn_mask_weights: models/cnn_mask_localizer_tennis_ball.pt
  cnn_weights: models/cnn_localizer_tennis_ball.pt
predictor:
  cnn_weights: models/cnn_predictor_tennis_ball.pt
robot:
  basket_mount:
    pad: memory_foam
    preload_n: 6.5
    damping_n_s_per_m: 16.0
