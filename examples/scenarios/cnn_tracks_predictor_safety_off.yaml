# The paper's two networks, the predictor trained on the paper's CNN localiser's tracks
# (drake-catch 0.12.0; models/cnn_predictor_cnn_tracks.md) instead of the colour filter's.
# Select with --localizer cnn --predictor cnn, or the experiment pipeline cnn+cnn.
perception:
  localizer: cnn
predictor:
  name: cnn
  cnn_weights: models/cnn_predictor_cnn_tracks.pt
# The same with the safety layer off (experiments record safety-on outcomes exactly).
judge:
  robot_safety: false
