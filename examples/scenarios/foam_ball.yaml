# The foam ball (issue 12; models/foam_ball.sdf): its drag, colour range and surface
# offset follow from the object (Scenario.for_object). The cnn_mask localiser uses the
# segmenter trained on foam-ball frames (models/cnn_mask_localizer_foam_ball.md). The bare
# cup: the padded one loses plush catches (objects_padded).
# Select with `--scenario examples/scenarios/foam_ball.yaml`.
throw:
  object: foam_ball
perception:
  cnn_mask_weights: models/cnn_mask_localizer_foam_ball.pt
