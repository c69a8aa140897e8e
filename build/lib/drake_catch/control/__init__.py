"""The paper's velocity controller, Drake's differential IK, and the joint controller."""
