# bottle_padded.yaml (the bottle in the padded cup) with the EKF told that each camera
# point is not the bottle's centre of mass: the middle of its body's cylinder, 4.8 cm from
# it along the axis (models/bottle.sdf), turns with the tumbling bottle, a spread of
# 4.8 / sqrt(3) = 2.8 cm per axis over attitudes uniform on the sphere
# (predictor.ekf.camera_centre_spread_m; drake_catch/scenario/).
throw:
  object: bottle
robot:
  basket_mount:
    pad: memory_foam
    preload_n: 6.5
    damping_n_s_per_m: 16.0
predictor:
  ekf:
    camera_centre_spread_m: 0.0277
