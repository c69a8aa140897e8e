# The paper's rigid cup, with Franka's safety layer off (violations are recorded, the
# throw goes on): the 0.7.0 results' hardware, and 0.8.0's rigid_basket run.
robot:
  basket_mount:
    kind: rigid
judge:
  robot_safety: false
