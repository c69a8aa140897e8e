"""Franka's joint limits for the Panda, once: what the arm, its controller and its guard obey.

Velocity from Franka's robot and interface specifications (the URDF's limits),
acceleration and jerk from libfranka's `include/franka/rate_limiting.h`
(kMaxJointAcceleration, kMaxJointJerk); docs/sources.md, "Franka Emika Panda".
"""

import numpy as np

# The FCI's control period, which libfranka's rate limits assume [s].
CONTROL_PERIOD_S = 1e-3
JOINT_VELOCITY_LIMITS_RAD_S = np.array([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61])
JOINT_ACCELERATION_LIMITS_RAD_S2 = np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0])
JOINT_JERK_LIMITS_RAD_S3 = np.array([7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0,
                                     10000.0])
