# The padded cup (ours, drake_catch/world/foam_pad.py) for lively or hard objects: the
# sprung cup with its bottom lined by a 6 cm memory-foam pad. Use it as an experiment's
# `--scenario padded_basket.yaml --param throw.object ...`, or add `throw: {object: ...}`.
# The pad's 68 g make the cup and carriage 0.268 kg, so the rail's preload rises from
# 5 N to 6.5 N (at least 0.268 kg x 22.8 m/s^2 = 6.11 N). The rail's damper is twice
# the default's: at 8 N s/m the 170 g bottle thrown from 6.7 m carried the cup to the
# rail's end stop (7.96 of 8 cm, tuning seed 3) and the stop's hit tripped Franka's
# reflex; at 16 N s/m it travelled 5.6 cm. Piglet's peak end-effector force with it:
# 16-27 N on tuning seeds 0-9 (Franka's reflex threshold: 40 N).
robot:
  basket_mount:
    pad: memory_foam
    preload_n: 6.5
    damping_n_s_per_m: 16.0
