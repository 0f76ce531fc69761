"""Errors shared across the layers (no imports: every module may use them)."""


class InputError(ValueError):
    """A value the library refuses before computing (a model too large, a bracket without a
    root): the CLI gives its one line and exit status 2, as for a bad option."""
