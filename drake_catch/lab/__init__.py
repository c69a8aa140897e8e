"""Lab procedures a real cell runs before it catches.

Calibrating the sensors' poses against a surveyed target and each other, and
identifying the toy's flight model from throws seen through the sensors. They build
whole cells, so they sit above the cell, beside the experiments.
"""
