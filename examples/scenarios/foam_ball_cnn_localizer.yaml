# foam_ball.yaml (the foam ball, its segmenter, the bare cup) with both of the paper's
# networks retrained for the foam ball: the CNN localiser (models/cnn_localizer_foam_ball.md)
# and the CNN predictor (models/cnn_predictor_foam_ball.md), for the paper's learned
# pipeline `cnn+cnn`.
throw:
  object: foam_ball
perception:
  cnn_mask_weights: models/cnn_mask_localizer_foam_ball.pt
  cnn_weights: models/cnn_localizer_foam_ball.pt
predictor:
  cnn_weights: models/cnn_predictor_foam_ball.pt
