# The paper's lab (issue 33): the default cell with what the paper's own hardware and
# text say differs from our defaults. Every key here is cited in docs/sources.md,
# "The paper's lab"; tests/test_paper_lab.py checks that. Franka's safety layer is off,
# as for the other compared studies.
camera:
  # The D435's colour module reads its rows out over about the frame period at 30 fps
  # (rolling-shutter artefacts scale with the frame rate, not the exposure). Users see
  # colour and depth in step at the top row of some cameras and at the bottom row of
  # others: the middle row here, colour row r exposed (r / 480 - 1/2) x 30 ms after the
  # depth imagers' global-shutter frame.
  rolling_shutter_readout_s: 0.030
  colour_depth_offset_s: -0.015
  # The depth imagers' auto-exposure starts at the stereo module's default, 8.5 ms.
  depth_exposure_s: 0.0085
perception:
  # The paper's CNN localiser retrained in this lab by the paper's recipe, on the colour
  # filter's labels (models/cnn_localizer_paper_lab.md).
  cnn_weights: models/cnn_localizer_paper_lab.pt
predictor:
  # The paper's CNN predictor retrained in this lab by the paper's recipe, on the colour
  # filter's tracks there (models/cnn_predictor_paper_lab.md).
  cnn_weights: models/cnn_predictor_paper_lab.pt
  # The paper's ballistic fit read as a curve in space: Y second degree and X first
  # degree in the depth Z, evaluated at Z = -0.4 m.
  ballistic_curve: depth
judge:
  robot_safety: false
