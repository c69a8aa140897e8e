# The arm option of drake-catch 0.5.0's held-out runs (sensors_vs_oracle_0.5,
# sweep_measured_latency_0.5): the default at the time they were made, off since.
diff_ik:
  follow_nearest_feasible: true
