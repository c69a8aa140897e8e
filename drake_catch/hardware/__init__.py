"""The real cell's devices: their wire formats and the sources that replay them.

Nothing here needs the hardware: each format is written from a simulated run and read
back, so a lab can test its recordings before the robot moves.
"""
