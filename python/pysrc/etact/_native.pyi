"""Type stubs of the native module etact._native (PyO3)."""

import os
from typing import Any, Literal, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt
from typing_extensions import TypeAlias

__all__ = [
    "ComputationError",
    "Design",
    "EtactWarning",
    "__version__",
    "fit_result",
    "sweep_columns",
    "sweep_outputs",
]

__version__: str

_Solver: TypeAlias = Literal["analytic", "fv"]
_Mechanics: TypeAlias = Literal["linear", "frame", "nonlinear"]
_Integrator: TypeAlias = Literal["cvode", "exact"]
_PathLike: TypeAlias = Union[str, "os.PathLike[str]"]

class ComputationError(RuntimeError):
    """A computation that failed (the command's exit code 1)."""

class EtactWarning(UserWarning):
    """A result outside the model's range of validity, or an implausible input."""

@final
class Design:
    """A validated actuator design: geometry, material, environment and drive (SI
    units, the layout of the parameter file), with the derived thermal problem."""

    @staticmethod
    def from_file(path: _PathLike, /) -> "Design":
        """Reads a parameter file (JSON, SI units)."""
    @staticmethod
    def from_dict(params: Mapping[str, Any], /) -> "Design":
        """A design from a dict with the layout of the parameter file."""
    @staticmethod
    def from_json(text: str, /) -> "Design":
        """A design from the text of a parameter file."""
    @staticmethod
    def paper(
        shape: Literal["V", "Z", "U", "line"] = "V",
        medium: Literal["vacuum", "air"] = "vacuum",
    ) -> "Design":
        """One of the paper's four Fig. 5 cases (Table 2–4, "V" or "Z"), the U of the
        comparison benchmark ("U", data/u-benchmark.json) or the line beam ("line",
        data/line-beam.json), in `medium`."""
    def with_overrides(self, overrides: Mapping[str, Any], /) -> "Design":
        """The same design with dotted keys set, e.g. {"geometry.beam_width": 3e-6}."""
    def to_dict(self) -> dict[str, Any]:
        """The parameters as a dict with the layout of the parameter file."""
    def to_json(self) -> str:
        """The parameters as the text of a parameter file."""
    def summary(
        self,
        solver: _Solver = "analytic",
        mechanics: _Mechanics = "linear",
        *,
        modes: int = 10,
        shuttle_expansion: bool = False,
        tolerance: Optional[float] = None,
        cells_per_beam: Optional[int] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        integrator: Optional[_Integrator] = None,
        constant_properties: bool = False,
    ) -> dict[str, Any]:
        """Steady state, eigenvalues, time constants, rise time and mechanics: the keys
        of `etact summary --json`."""
    def simulate(
        self,
        times: Optional[Union[Sequence[float], npt.ArrayLike]] = None,
        samples: int = 801,
        solver: _Solver = "analytic",
        mechanics: _Mechanics = "linear",
        *,
        shuttle_expansion: bool = False,
        tolerance: Optional[float] = None,
        cells_per_beam: Optional[int] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        integrator: Optional[_Integrator] = None,
        constant_properties: bool = False,
    ) -> dict[str, npt.NDArray[Any]]:
        """The time response: the columns of `etact simulate` as NumPy arrays
        (time_s, phase, beam_mean_rise_K, shuttle_mid_rise_K, max_rise_K,
        beam_mean_temperature_K, shuttle_mid_temperature_K, max_temperature_K,
        displacement_m, force_N, resistance_ohm)."""
    def profile(
        self,
        t: float,
        points: int = 401,
        solver: _Solver = "analytic",
        *,
        tolerance: Optional[float] = None,
        cells_per_beam: Optional[int] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        integrator: Optional[_Integrator] = None,
        constant_properties: bool = False,
    ) -> dict[str, Any]:
        """The rise along the actuator at time t [s]: time_s, x_m, rise_K,
        temperature_K."""
    def cycles(
        self,
        period: float,
        duty: float = 0.5,
        cycles: int = 1000,
        settle: float = 1e-3,
        solver: _Solver = "analytic",
        mechanics: _Mechanics = "linear",
        *,
        shuttle_expansion: bool = False,
        tolerance: Optional[float] = None,
        cells_per_beam: Optional[int] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        integrator: Optional[_Integrator] = None,
        constant_properties: bool = False,
    ) -> dict[str, Any]:
        """A pulse train cycle by cycle until its periodic steady state, as
        `etact cycles --json` (the cycles as NumPy columns)."""
    def frequency_response(
        self,
        frequencies: Union[Sequence[float], npt.ArrayLike],
        solver: _Solver = "analytic",
        *,
        tolerance: Optional[float] = None,
        cells_per_beam: Optional[int] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        constant_properties: bool = False,
    ) -> dict[str, Any]:
        """The small-signal frequency response about the DC drive, as
        `etact frequency-response --format json` (frequency_Hz and each output's
        magnitude, magnitude_dB, phase_deg as NumPy arrays; cutoff_Hz by output)."""
    def max_frequency(
        self,
        residual: float,
        duty: float = 0.5,
        solver: _Solver = "analytic",
        mechanics: _Mechanics = "linear",
        *,
        shuttle_expansion: bool = False,
        tolerance: Optional[float] = None,
        cells_per_beam: Optional[int] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        integrator: Optional[_Integrator] = None,
        constant_properties: bool = False,
    ) -> dict[str, float]:
        """The highest pulse frequency whose residual displacement stays below
        `residual` × the stroke: max_frequency_Hz, duty, residual, stroke_m."""
    def _rust_summary_seconds(
        self, repeat: int = 1000, solver: _Solver = "analytic", mechanics: _Mechanics = "linear"
    ) -> float: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __reduce__(self) -> Tuple[Any, Tuple[str]]: ...

def fit_result(
    design: Design,
    data: Sequence[Union[_PathLike, Tuple[str, str]]],
    free: Sequence[Tuple[str, Optional[Tuple[float, float]]]],
    solver: _Solver = "analytic",
    mechanics: _Mechanics = "linear",
    *,
    starts: int = 4,
    frequency_output: str = "displacement_m",
    frequency_drive: Literal["small-signal", "ac"] = "small-signal",
    shuttle_expansion: bool = False,
    tolerance: Optional[float] = None,
    cells_per_beam: Optional[int] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    integrator: Optional[_Integrator] = None,
    constant_properties: bool = False,
) -> dict[str, Any]:
    """A fit through etact-fit: the JSON of `etact fit --format json` and `params`.
    Each data set is the path of a CSV file or a tuple (label, CSV text); each free
    key a tuple (key, None or (lo, hi))."""

def sweep_columns(
    spec: Union[Mapping[str, Any], _PathLike],
    solver: _Solver = "analytic",
    *,
    threads: Optional[int] = None,
    tolerance: Optional[float] = None,
    cells_per_beam: Optional[int] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    integrator: Optional[_Integrator] = None,
    constant_properties: bool = False,
) -> Tuple[dict[str, np.ndarray], dict[str, Any]]:
    """A sweep through the core of `etact sweep`: (columns, info)."""

def sweep_outputs() -> list[Tuple[str, str]]:
    """The outputs a sweep can compute, as (name, description) pairs."""
