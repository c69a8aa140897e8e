judge:
  robot_safety: false
