"""Gymnasium environments of the catching cell (needs the `gym` extra: gymnasium).

Importing this package registers DrakeCatch-v0, so that
`gymnasium.make("DrakeCatch-v0", observation="track", action="goal")` builds it.
"""

from gymnasium.envs.registration import register

from drake_catch.gym.env import DrakeCatchEnv

register(id="DrakeCatch-v0", entry_point="drake_catch.gym.env:DrakeCatchEnv")

__all__ = ["DrakeCatchEnv"]
