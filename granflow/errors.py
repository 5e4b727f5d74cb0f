"""Exceptions that carry a message meant for the user, not a traceback.

``InputError`` (and its subclasses) is bad input: the CLI prints its message on one line and
exits with code 2. ``NumericalError`` is a run that went numerically wrong: the CLI prints it and
exits with code 3, after the output written so far has been closed cleanly.
"""


class InputError(Exception):
    """Bad input: a config key, a file or a value. ``str(exc)`` is the one-line message."""


class ConfigError(InputError):
    """A config value is invalid; ``path`` is the dotted key path (may be empty)."""

    def __init__(self, path, message):
        self.path = path
        self.message = message
        super().__init__(f"{path}: {message}" if path else message)

    def under(self, prefix):
        """The same error with ``prefix`` prepended to its key path."""
        path = f"{prefix}.{self.path}" if self.path else prefix
        return ConfigError(path, self.message)


class PluginError(InputError):
    """A plugin failed to load or registered a duplicate component name."""


class NumericalError(RuntimeError):
    """The run went numerically wrong (NaN, Inf, an overlap beyond the configured bound)."""
