"""The cell split as Drake's hardware_sim pattern: a station and a catcher joined by LCM.

The station (`station.build_station`) holds what a lab's hardware is: the plant, the
thrower, the sensors' physics and rendering, a simulated drake-franka-driver, and the
judge. The catcher (`catcher.build_catcher`) holds what runs on the lab's computer: the
localisers, the predictor, the velocity controller, differential IK and the PandaGuard.
`link` runs them in lockstep over any LCM (in one process or two) and measures the link.
"""
