# The paper's lab with the D435's colour and depth in step at the bottom row of the frame
# (issue 33), the other end of the range the middle row of paper_lab.yaml sits in. It
# differs from paper_lab.yaml in that one camera key and in the networks, retrained here
# by the paper's recipe. Every key is cited in docs/sources.md, "The paper's lab, in step
# at the bottom row"; tests/test_paper_lab.py checks that.
camera:
  # The D435's colour module reads its rows out over about the frame period at 30 fps.
  # In step at the bottom row, as librealsense #5867 saw it: colour row r exposed
  # (r / 480 - 1) x 30 ms after the depth imagers' global-shutter frame.
  rolling_shutter_readout_s: 0.030
  colour_depth_offset_s: -0.030
  # The depth imagers' auto-exposure starts at the stereo module's default, 8.5 ms.
  depth_exposure_s: 0.0085
perception:
  # The paper's CNN localiser retrained in this lab by the paper's recipe, on the colour
  # filter's labels (models/cnn_localizer_paper_lab_bottom_row.md).
  cnn_weights: models/cnn_localizer_paper_lab_bottom_row.pt
predictor:
  # The paper's CNN predictor retrained in this lab by the paper's recipe, on the colour
  # filter's tracks there (models/cnn_predictor_paper_lab_bottom_row.md).
  cnn_weights: models/cnn_predictor_paper_lab_bottom_row.pt
  # The paper's ballistic fit read as a curve in space: Y second degree and X first
  # degree in the depth Z, evaluated at Z = -0.4 m.
  ballistic_curve: depth
judge:
  robot_safety: false
