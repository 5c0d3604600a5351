"""Exudyn glue: items created by ``Create...(mbs, ...)`` calls that return item indices."""
from .rotor import (CreateRotor, CreateLinearBearing, RotorModel, AddStepFunction,
                    RotorSimulationSettings, SolveRotor)

__all__ = ["CreateRotor", "CreateLinearBearing", "RotorModel", "AddStepFunction",
           "RotorSimulationSettings", "SolveRotor"]
