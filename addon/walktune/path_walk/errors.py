"""The one error type of the path walk's Python layer."""


class PathWalkError(ValueError):
    """A path, its segments or a walk request is invalid; the message names the source and field."""
