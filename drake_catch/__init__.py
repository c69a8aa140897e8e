"""drake-catch: a Franka Panda catching a thrown Piglet, as a Drake systems diagram."""

# Kept equal to pyproject.toml's version (tested); experiment records carry it.
__version__ = "0.13.0"
