"""Diagnostics (components): measurements taken from a run without changing it."""
from granflow.diagnostics.base import Diagnostic, Variable

BUILTIN_DIAGNOSTICS = ()

__all__ = ["Diagnostic", "Variable", "BUILTIN_DIAGNOSTICS"]
