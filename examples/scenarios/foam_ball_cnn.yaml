# foam_ball.yaml (the foam ball, its segmenter, the bare cup) with the paper's CNN
# predictor retrained on foam-ball tracks (models/cnn_predictor_foam_ball.md).
throw:
  object: foam_ball
perception:
  cnn_mask_weights: models/cnn_mask_localizer_foam_ball.pt
predictor:
  cnn_weights: models/cnn_predictor_foam_ball.pt
