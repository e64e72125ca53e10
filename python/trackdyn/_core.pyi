"""Type stubs of the compiled module `trackdyn._core`."""

from os import PathLike
from typing import Any, Callable, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

class TrackdynError(Exception): ...
class ScenarioError(TrackdynError): ...
class InvalidValueError(ScenarioError):
    field: str
    value: str
    rule: str
class ResourceError(TrackdynError): ...
class SimulationError(TrackdynError): ...
class OutputError(TrackdynError): ...
class Interrupted(TrackdynError): ...

class Scenario:
    """A loaded, checked scenario."""
    @staticmethod
    def load(path: Union[str, PathLike], set: Optional[Sequence[str]] = None) -> Scenario: ...
    @staticmethod
    def from_toml(text: str, set: Optional[Sequence[str]] = None, origin: str = "<toml>") -> Scenario: ...
    @staticmethod
    def from_dict(d: dict, set: Optional[Sequence[str]] = None) -> Scenario: ...
    def with_set(self, set: Sequence[str]) -> Scenario: ...
    def to_dict(self) -> dict: ...
    def to_toml(self) -> str: ...
    def estimate(self) -> dict: ...
    @property
    def warnings(self) -> list[str]: ...
    def provenance(self) -> dict: ...
    @property
    def set(self) -> list[str]: ...
    @property
    def title(self) -> str: ...
    @property
    def path(self) -> Optional[str]: ...

class RunResult:
    """What a run produced."""
    @property
    def columns(self) -> list[str]: ...
    @property
    def history(self) -> dict[str, npt.NDArray[np.float64]]: ...
    @property
    def history_array(self) -> npt.NDArray[np.float64]: ...
    @property
    def sample_interval_s(self) -> float: ...
    @property
    def summary(self) -> dict[str, Any]: ...
    @property
    def impacts(self) -> list[dict[str, Any]]: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def timing(self) -> dict[str, Any]: ...
    @property
    def path(self) -> Optional[str]: ...
    @property
    def provenance(self) -> dict[str, Any]: ...
    def __getitem__(self, name: str) -> npt.NDArray[np.float64]: ...

def schema(json: bool = False) -> Union[str, dict]: ...
def run(
    scenario: Scenario,
    out: Optional[str] = None,
    callback: Optional[Callable[[int, int, float], Optional[bool]]] = None,
    max_memory: Optional[str] = None,
    max_steps: Optional[float] = None,
) -> RunResult: ...
def modes(
    scenario: Scenario,
    max_frequency_hz: float = 2000.0,
    damped: bool = True,
    out: Optional[str] = None,
    max_memory: Optional[str] = None,
) -> dict[str, Any]: ...
def receptance(
    scenario: Scenario,
    out: str,
    f_min_hz: float = 1.0,
    f_max_hz: Optional[float] = None,
    points: int = 2000,
    max_memory: Optional[str] = None,
) -> dict[str, Any]: ...
def montecarlo(
    scenario: Scenario,
    out: str,
    runs: int,
    seed: int = 1,
    sample: Optional[Sequence[str]] = None,
    quantities: Optional[Sequence[str]] = None,
    threads: Optional[int] = None,
    max_memory: Optional[str] = None,
) -> dict[str, Any]: ...
def sweep(
    scenario: Scenario,
    out: str,
    vary: Sequence[str],
    analysis: str = "run",
    threads: Optional[int] = None,
    max_memory: Optional[str] = None,
) -> str: ...
def spectrum(
    scenario: Optional[Scenario],
    out: str,
    from_run: Optional[str] = None,
    signals: Optional[Sequence[str]] = None,
    predict: bool = False,
    points: int = 2000,
    settle_s: Optional[float] = None,
    segment_s: Optional[float] = None,
    f_min_hz: Optional[float] = None,
    f_max_hz: Optional[float] = None,
    prominence_db: float = 6.0,
    callback: Optional[Callable[[int, int, float], Optional[bool]]] = None,
    max_memory: Optional[str] = None,
) -> dict[str, Any]: ...
def roughness(
    spectrum: str,
    out: Optional[str] = None,
    band_m: Optional[tuple[float, float]] = None,
    length_m: float = 1000.0,
    dx_m: Optional[float] = None,
    start_m: float = 0.0,
    seed: int = 1,
    method: str = "fft",
    cosines: int = 1000,
    random_amplitudes: bool = False,
    max_memory: Optional[str] = None,
) -> dict[str, Any]: ...
