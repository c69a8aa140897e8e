# The tennis ball (issue 12; models/tennis_ball.sdf): its drag, colour range and surface
# offset follow from the object (Scenario.for_object). Select with
# `--scenario examples/results/tennis_ball.yaml`.
throw:
  object: tennis_ball
