# tennis_ball_padded.yaml (the tennis ball, its segmenter, the padded cup) with our
# long-window CNN predictor retrained on tennis-ball tracks
# (models/cnn_predictor_long_tennis_ball.md; 30 track points).
throw:
  object: tennis_ball
perception:
  cnn_mask_weights: models/cnn_mask_localizer_tennis_ball.pt
predictor:
  cnn_weights: models/cnn_predictor_long_tennis_ball.pt
  cnn_window: 30
robot:
  basket_mount:
    pad: memory_foam
    preload_n: 6.5
    damping_n_s_per_m: 16.0
