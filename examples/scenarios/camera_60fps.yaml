# The D435 streaming colour and depth at 640x480, 60 fps (it supports both), with the same
# 10 ms colour and 4 ms depth exposures; everything else at the defaults.
camera:
  fps: 60.0
