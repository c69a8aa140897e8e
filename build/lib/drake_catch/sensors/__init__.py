"""Sensor models: the D435 RGB-D camera on Drake's RgbdSensor, and the IWR1443 radar."""
