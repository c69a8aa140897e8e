# A Piglet without air drag (diagnosis of the paper's drag-free ballistic fit).
aerodynamics:
  drag_coefficient: 0.0
