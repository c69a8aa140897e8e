"""Errors of the networks' files, importable without torch (the CLI reports them)."""


class WeightsError(ValueError):
    """A weights file that cannot be used; the message is one line naming the file."""
