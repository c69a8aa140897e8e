# tennis_ball_padded.yaml (the tennis ball, its segmenter, the padded cup) with the paper's
# CNN predictor retrained on tennis-ball tracks (models/cnn_predictor_tennis_ball.md): the
# Piglet-trained one does not carry over to the ball's lower drag. With
# `--pipeline cnn_mask+cnn` both networks are the tennis ball's own (the segmenter is
# ours); tennis_ball_padded_cnn_localizer.yaml has the paper's two for `cnn+cnn`.
throw:
  object: tennis_ball
perception:
  cnn_mask_weights: models/cnn_mask_localizer_tennis_ball.pt
predictor:
  cnn_weights: models/cnn_predictor_tennis_ball.pt
robot:
  basket_mount:
    pad: memory_foam
    preload_n: 6.5
    damping_n_s_per_m: 16.0
