# The tennis ball caught in the padded cup (drake_catch/world/foam_pad.py): the bare cup
# returns it at 0.62 of its impact speed and most balls bounce out (objects). As
# tennis_ball.yaml (its drag, colour range, surface offset and the segmenter trained on
# tennis-ball frames), in padded_basket.yaml's cup: its bottom lined by a 6 cm
# memory-foam pad, a stronger preload for the pad's 68 g, and a stiffer rail damper.
throw:
  object: tennis_ball
perception:
  cnn_mask_weights: models/cnn_mask_localizer_tennis_ball.pt
robot:
  basket_mount:
    pad: memory_foam
    preload_n: 6.5
    damping_n_s_per_m: 16.0
