"""Airship flight dynamics after Li & Nahon (2007), from Python.

The model is the Rust library of the ``airship`` command; every result here is the command's:
a dict is the object its ``--json`` prints, a time history the columns of its CSV. See
docs/python.md for the reference.

    import airship
    m = airship.Model(airship.Vehicle.builtin("skyship500"))
    lin = m.linearize(12.861)
    sim = airship.Simulation(m, trim=12.861)
    x = sim.step(elevator_deg=-1.0)
"""

from ._airship import (
    STATE_LAYOUT,
    Linearization,
    Model,
    Simulation,
    Vehicle,
    batch,
    builtins,
    read_variations,
    simulate,
)
from .campaign import campaign
from .errors import (
    AirshipError,
    InternalError,
    ScenarioError,
    SimulationError,
    TrimError,
    VehicleError,
)

__all__ = [
    "STATE_LAYOUT",
    "AirshipError",
    "InternalError",
    "Linearization",
    "Model",
    "ScenarioError",
    "Simulation",
    "SimulationError",
    "TrimError",
    "Vehicle",
    "VehicleError",
    "batch",
    "builtins",
    "campaign",
    "read_variations",
    "simulate",
]
