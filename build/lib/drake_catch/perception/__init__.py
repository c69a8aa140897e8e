"""Localisers (sensor frames in, `Detection | NoDetection` out) and the track."""
