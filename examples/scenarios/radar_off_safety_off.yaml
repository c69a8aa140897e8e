# The default cell without the radar's points (the camera alone feeds the track), with
# Franka's safety layer off as in the compared studies: what the radar's points cost the
# paper's unweighted ballistic fit (issue 33's evidence).
perception:
  radar: false
judge:
  robot_safety: false
