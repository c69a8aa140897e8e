"""Errors of the datasets, importable without torch (the CLI reports them)."""


class DatasetError(ValueError):
    """A dataset folder that cannot be used; the message is one line naming the file."""
