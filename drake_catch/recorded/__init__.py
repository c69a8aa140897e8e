"""Predictors on recorded trajectories (motion capture), without the simulator."""
