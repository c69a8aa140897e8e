# The paper's CNN localiser with our long-window predictor trained on that localiser's
# tracks (drake-catch 0.12.0; models/cnn_predictor_long_cnn_tracks.md). Select with
# --localizer cnn --predictor cnn, or the experiment pipeline cnn+cnn.
perception:
  localizer: cnn
predictor:
  name: cnn
  cnn_weights: models/cnn_predictor_long_cnn_tracks.pt
  cnn_window: 30
