# The tennis ball (issue 12; models/tennis_ball.sdf): its drag, colour range and surface
# offset follow from the object (Scenario.for_object). The cnn_mask localiser uses the
# segmenter trained on tennis-ball frames (models/cnn_mask_localizer_tennis_ball.md).
# Select with `--scenario examples/scenarios/tennis_ball.yaml`.
throw:
  object: tennis_ball
perception:
  cnn_mask_weights: models/cnn_mask_localizer_tennis_ball.pt
