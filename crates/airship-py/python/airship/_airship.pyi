"""Type stubs of the extension module (docs/python.md is the reference)."""

from os import PathLike
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
Job = Union[str, Mapping[str, Any]]

#: The entries of a state vector: u v w (m/s, body axes), p q r (rad/s), the attitude
#: quaternion qw qx qy qz (body to NED), north east down (m).
STATE_LAYOUT: List[str]

class Vehicle:
    """A vehicle description (a vehicle file), parsed and validated."""

    @staticmethod
    def builtin(name: str) -> "Vehicle":
        """A built-in vehicle: skyship500, lotte, ellipsoid."""
    @staticmethod
    def from_file(path: Union[str, "PathLike[str]"]) -> "Vehicle":
        """A vehicle file (TOML)."""
    @staticmethod
    def from_toml(text: str, name: str = "<string>") -> "Vehicle":
        """A vehicle file's text; `name` is what error messages call it."""
    def to_dict(self) -> Dict[str, Any]:
        """The resolved vehicle: the object `airship vehicle --json` prints."""
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def toml(self) -> str: ...

class Linearization:
    """dx/dt = A x + B u, y = C x + D u about a trim (deviations from it)."""

    @property
    def A(self) -> FloatArray: ...
    @property
    def B(self) -> FloatArray: ...
    @property
    def C(self) -> FloatArray: ...
    @property
    def D(self) -> FloatArray: ...
    @property
    def states(self) -> List[str]: ...
    @property
    def state_units(self) -> List[str]: ...
    @property
    def inputs(self) -> List[str]: ...
    @property
    def input_units(self) -> List[str]: ...
    @property
    def trim(self) -> Dict[str, Any]: ...
    @property
    def speed_m_s(self) -> float: ...
    def to_dict(self) -> Dict[str, Any]:
        """The object `airship linearize --json` prints (without `files`)."""
    def to_control(self) -> Any:
        """A control.StateSpace with the state, input and output names."""

class Model:
    """The model of a vehicle (geometry precomputed once)."""

    def __init__(self, vehicle: Vehicle) -> None: ...
    @property
    def vehicle(self) -> Vehicle: ...
    def added_mass(self) -> Dict[str, Any]:
        """hull, fins, total: 6x6 arrays (u v w p q r, SI, about the CV)."""
    def forces(
        self, speed: float, alpha_deg: float = 0.0, beta_deg: float = 0.0, **controls: float
    ) -> Dict[str, Any]:
        """Every term's force and moment: `airship forces --json`."""
    def derivative(
        self, state: Sequence[float], controls: Optional[Mapping[str, float]] = None
    ) -> FloatArray:
        """d/dt of a 13-value state (STATE_LAYOUT)."""
    def trim(
        self,
        speed: float,
        climb_deg: float = 0.0,
        turn_rate_deg_s: float = 0.0,
        aids: Iterable[str] = (),
    ) -> Dict[str, Any]:
        """The trim and its stability: `airship trim --json`."""
    def linearize(self, speed: float) -> Linearization: ...
    def modes(self, speeds: Sequence[float]) -> Dict[str, Any]:
        """The mode sweep: `airship modes --json`."""
    def bode(
        self, speed: float, input: str, output: str, w: Sequence[float]
    ) -> Dict[str, Any]:
        """The frequency response at `w` (rad/s): `airship bode --json`, numpy arrays."""
    def turn(self, speed: float, rudder_deg: Sequence[float]) -> Dict[str, Any]:
        """Steady turns: `airship turn --json`."""

class Simulation:
    """A flight advanced one step at a time with the commands given at each step."""

    def __init__(
        self,
        model: Model,
        trim: Union[float, Mapping[str, Any], None] = None,
        initial: Optional[Sequence[float]] = None,
        controls: Optional[Mapping[str, float]] = None,
        step: float = 0.01,
        integrator: str = "rk4",
        tolerance: float = 1e-8,
    ) -> None: ...
    def step(self, **controls: float) -> FloatArray:
        """One step holding the given commands; the new state (STATE_LAYOUT)."""
    @property
    def state(self) -> FloatArray: ...
    @property
    def time(self) -> float: ...
    @property
    def euler(self) -> FloatArray:
        """Roll, pitch, yaw (rad, 3-2-1)."""
    def history(self) -> Dict[str, FloatArray]:
        """Every step so far, as the columns of time_history.csv."""

def simulate(scenario: str, duration: Optional[float] = None) -> Dict[str, FloatArray]:
    """A scenario (name, path or text) flown as `airship simulate`; the CSV's columns."""

def batch(
    jobs: Iterable[Job], threads: Optional[int] = None, duration: Optional[float] = None
) -> Dict[str, Any]:
    """Many flights in parallel as `airship batch`; the summary table as columns."""

def read_variations(path: Union[str, "PathLike[str]"]) -> List[Dict[str, Any]]:
    """A --variations CSV as jobs without their scenario."""

def builtins() -> Dict[str, Tuple[str, ...]]:
    """The built-in vehicles and scenarios by name."""
