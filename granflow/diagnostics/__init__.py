"""Diagnostics (components): measurements taken from a run without changing it."""
from granflow.diagnostics.base import Diagnostic, TimingOption
from granflow.variable import Column, Variable
from granflow.diagnostics.collisions import CollisionTyping
from granflow.diagnostics.flux_estimators import FluxEstimators
from granflow.diagnostics.heat_flux import HeatFlux
from granflow.diagnostics.profiles import Profiles
from granflow.diagnostics.segregation import Segregation

BUILTIN_DIAGNOSTICS = (HeatFlux, CollisionTyping, Profiles, Segregation, FluxEstimators)

__all__ = ["Diagnostic", "TimingOption", "Variable", "Column", "HeatFlux", "CollisionTyping", "Profiles", "Segregation",
           "FluxEstimators", "BUILTIN_DIAGNOSTICS"]
