# The paper's predictor trained on colour-filter and CNN-localiser tracks together
# (drake-catch 0.12.0; models/cnn_predictor_mix.md): one network for either localiser.
# Select with --predictor cnn and either localiser, or the experiment pipelines
# colour+cnn and cnn+cnn.
predictor:
  name: cnn
  cnn_weights: models/cnn_predictor_mix.pt
