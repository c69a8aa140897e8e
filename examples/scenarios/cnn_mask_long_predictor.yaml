# Our learned pipeline (drake-catch 0.10.0): the cnn_mask localiser and a CNN predictor
# of the paper's design with a 30-point window and standardised inputs, trained on the
# tracks the cnn_mask localiser produces (models/cnn_predictor_long.md). Select with
# --localizer cnn_mask --predictor cnn, or the experiment pipeline cnn_mask+cnn.
perception:
  localizer: cnn_mask
predictor:
  name: cnn
  cnn_weights: models/cnn_predictor_long.pt
  cnn_window: 30
