"""The physical world: model files, the thrower, and the air around Piglet."""
