"""Exudyn glue: items created by ``Create...(mbs, ...)`` calls that return item indices."""
from .rotor import (CreateRotor, CreateLinearBearing, RotorModel, AddStepFunction,
                    RotorSimulationSettings, SolveRotor)
from .bearings import (CreateJournalBearing, CreateSemiFloatingRingBearing,
                       CreateFullFloatingRingBearing, CreateThrustBearing, CreateBearingBody,
                       JournalBearing, RingBearing, ThrustBearing, GetBearings)
from .connectors import (CreateJournalBearingConnector, CreateThrustBearingConnector,
                         ConnectorBearing, GetConnectorBearings)

__all__ = ["CreateRotor", "CreateLinearBearing", "RotorModel", "AddStepFunction",
           "RotorSimulationSettings", "SolveRotor", "CreateJournalBearing",
           "CreateSemiFloatingRingBearing", "CreateFullFloatingRingBearing",
           "CreateThrustBearing", "CreateBearingBody", "JournalBearing", "RingBearing",
           "ThrustBearing", "GetBearings", "CreateJournalBearingConnector",
           "CreateThrustBearingConnector", "ConnectorBearing", "GetConnectorBearings"]
