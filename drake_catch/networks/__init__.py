"""The learned pipeline's runtime: the networks, their inputs and their weights files.

The closed loop (perception.cnn_localizer, prediction.cnn) and the training code
(drake_catch.learning, on top) both import from here; nothing here imports
drake_catch.learning or builds a cell, so running the CNNs needs no training code.
"""
