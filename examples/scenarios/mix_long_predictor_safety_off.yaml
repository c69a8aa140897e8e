# Our long-window predictor trained on the colour filter's and the paper's CNN
# localiser's tracks together (drake-catch 0.13.0; models/cnn_predictor_long_mix.md):
# one predictor for either localiser. Select the localiser with --localizer colour|cnn
# --predictor cnn, or the experiment pipelines colour+cnn and cnn+cnn.
predictor:
  name: cnn
  cnn_weights: models/cnn_predictor_long_mix.pt
  cnn_window: 30
# The same with the safety layer off (experiments record safety-on outcomes exactly).
judge:
  robot_safety: false
