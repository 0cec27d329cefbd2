"""Dynamics of V- and Z-shaped electrothermal MEMS microactuators, from Python.

The models of the ``etact`` command and libraries (Rust), NumPy arrays in and out:

- :class:`Design` — a validated parameter set (SI units, the layout of the parameter
  file): ``Design.from_file(path)``, ``Design.from_dict(d)``, ``Design.paper("V", "air")``,
  ``d.with_overrides({"geometry.beam_width": 3e-6})``, ``d.to_dict()``;
- ``d.summary(solver="analytic"|"fv", mechanics="linear"|"frame"|"nonlinear")`` — a dict
  with the keys of ``etact summary --json``;
- ``d.simulate(times=None, samples=801)`` — the columns of ``etact simulate`` as NumPy
  arrays; ``d.profile(t, points)``, ``d.cycles(period, duty)``,
  ``d.max_frequency(residual, duty)``;
- :func:`sweep` — a design-space sweep through the core of ``etact sweep``, as NumPy
  columns or a pandas DataFrame;
- :func:`fit` — keys of a design fitted to measured data (pandas DataFrames or CSV
  files), with standard errors, 95 % intervals and correlations.

Bad input raises ``ValueError`` with the command's one-line message, naming the field;
a failed computation raises :class:`ComputationError`; results outside the model's
range of validity emit :class:`EtactWarning`.

>>> import etact
>>> d = etact.Design.paper("V", "vacuum")
>>> s = d.summary()
>>> sorted(s["steady"])[:2]
['beam_mean_rise_K', 'beam_mean_temperature_K']
"""

from __future__ import annotations

import os
import warnings
from typing import Any, Literal, Mapping, Optional, Sequence, Tuple, Union

try:
    from ._native import ComputationError, Design, EtactWarning, __version__
except ImportError as e:  # the source tree python/etact, not the installed package
    raise ImportError(
        f"etact's native module is missing ({e}): this is the source directory "
        f"{os.path.dirname(__file__)}; install the package with `pip install ./python`"
    ) from e
from ._native import fit_result as _fit_result
from ._native import sweep_columns as _sweep_columns
from ._native import sweep_outputs as _sweep_outputs

__all__ = [
    "ComputationError",
    "Design",
    "EtactWarning",
    "__version__",
    "fit",
    "sweep",
    "sweep_outputs",
]


def sweep(
    spec: Union[Mapping[str, Any], str, "os.PathLike[str]"],
    solver: Literal["analytic", "fv"] = "analytic",
    *,
    threads: Optional[int] = None,
    as_frame: Optional[bool] = None,
    tolerance: Optional[float] = None,
    cells_per_beam: Optional[int] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    integrator: Optional[Literal["cvode", "exact"]] = None,
    constant_properties: bool = False,
) -> Any:
    """Evaluates the designs of a sweep spec through the core of ``etact sweep``.

    ``spec`` is a dict with the layout of the command's spec file, or the path of one::

        {"base": "data/paper-table2-v.json",        # a path, a dict or a Design
         "vary": {"geometry.half_span": {"range": [100e-6, 400e-6], "steps": 4},
                  "drive.voltage": {"values": [2, 4]}},
         "outputs": ["steady.beam_mean_rise_K", "rise_time_s", "displacement_m"],
         "constraints": ["displacement_m >= 1e-6"]}

    The varied keys keep the dict's order (the first varies slowest in a grid). A
    relative ``base`` path is looked up beside a spec file, and in the current
    directory for a dict. Designs are evaluated on ``threads`` threads (all cores by
    default) with the GIL released.

    Returns one row per design — ``design``, the varied keys, the outputs,
    ``feasible``, ``pareto`` (if asked for) and ``error`` — as a pandas DataFrame if
    pandas is installed (or ``as_frame=True``), else (or with ``as_frame=False``) a
    dict of NumPy arrays. A DataFrame's ``attrs`` hold ``evaluated``, ``errors``,
    ``feasible``, ``elapsed_s``, ``infeasible`` and ``note`` (the command's note on the
    voltage in the linear model). No design meeting the constraints (the command's
    failure) emits an :class:`EtactWarning`.

    The keys a spec may vary are every number of the parameter file: those of the
    base design's shape (the U's arm keys, ``geometry.beam_length`` of a line beam,
    the V and Z keys), ``drive.voltage`` or ``drive.current`` (varying the current
    switches a voltage-driven base to a current drive), and the numbers of
    ``material.temperature_dependence``. The closed form assumes constant
    properties: a base design with laws, or varied laws, need ``solver="fv"`` (or,
    for a base with laws, ``constant_properties=True``, the closed form at the
    ambient values).

    Raises ``ValueError`` with the command's message for a bad spec (unknown key or
    output, a key the base design's shape does not have, a base design that is not
    valid, an empty range, laws with the closed form).
    """
    columns, info = _sweep_columns(
        spec,
        solver,
        threads=threads,
        tolerance=tolerance,
        cells_per_beam=cells_per_beam,
        rtol=rtol,
        atol=atol,
        integrator=integrator,
        constant_properties=constant_properties,
    )
    if info["infeasible"]:
        warnings.warn(info["infeasible"], EtactWarning, stacklevel=2)
    if as_frame is None or as_frame:
        try:
            import pandas  # type: ignore[import-untyped, unused-ignore]
        except ImportError:
            if as_frame:
                raise
        else:
            frame = pandas.DataFrame(columns)
            frame.attrs.update(info)
            return frame
    return columns


def sweep_outputs() -> dict[str, str]:
    """The outputs a sweep can compute beside the summary's keys: name → description."""
    return dict(_sweep_outputs())


# The axis columns of a data set: a transient, a quasi-static curve, a frequency response.
_AXES = ("time_s", "voltage_V", "current_A", "frequency_Hz")


def _data_source(item: Any, label: str) -> Any:
    """A data set for the native module: a path, or (label, CSV text) of a DataFrame."""
    if isinstance(item, (str, os.PathLike)):
        return item
    if hasattr(item, "to_csv") and hasattr(item, "columns"):
        # A pandas DataFrame: written as CSV (the library reads it as it reads a file);
        # an index named as an axis column (df.set_index("time_s")) is kept.
        index = getattr(item.index, "name", None) in _AXES
        return (label, item.to_csv(index=index))
    raise ValueError(
        f"{label}: a value of type `{type(item).__name__}` is not a data set "
        f"(give a pandas DataFrame or the path of a CSV file)"
    )


def _free_keys(free: Any) -> list:
    """``free`` as a list of (key, None or (lo, hi))."""
    if isinstance(free, str):
        free = [free]
    items = list(free.items()) if isinstance(free, Mapping) else [(k, None) for k in free]
    out = []
    for key, bounds in items:
        if not isinstance(key, str):
            raise ValueError(
                f"free key {key!r} is not a string (a dotted key such as \"material.resistivity\")"
            )
        if bounds is not None:
            try:
                lo, hi = (float(b) for b in bounds)
            except (TypeError, ValueError):
                raise ValueError(
                    f"free key `{key}`: bounds {bounds!r} are not (lo, hi), two numbers, or None"
                ) from None
            bounds = (lo, hi)
        out.append((key, bounds))
    return out


def _frame(dataset: Mapping[str, Any], pandas: Any) -> Any:
    """One data set against the fit: the axis, then ``<name>`` and ``<name>_model``."""
    import numpy

    columns = {dataset["axis_name"]: numpy.asarray(dataset["axis"], dtype=float)}
    for s in dataset["series"]:
        columns[s["name"]] = numpy.asarray(s["data"], dtype=float)
        columns[s["name"] + "_model"] = numpy.asarray(s["model"], dtype=float)
    if pandas is None:
        return columns
    frame = pandas.DataFrame(columns)
    frame.attrs.update(label=dataset["label"], kind=dataset["kind"])
    return frame


def fit(
    design: Union[Design, Mapping[str, Any], str, "os.PathLike[str]"],
    data: Any,
    free: Union[Sequence[str], Mapping[str, Optional[Tuple[float, float]]], str],
    *,
    solver: Literal["analytic", "fv"] = "analytic",
    mechanics: Literal["linear", "frame", "nonlinear"] = "linear",
    starts: int = 4,
    frequency_output: str = "displacement_m",
    frequency_drive: Literal["small-signal", "ac"] = "small-signal",
    shuttle_expansion: bool = False,
    tolerance: Optional[float] = None,
    cells_per_beam: Optional[int] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    integrator: Optional[Literal["cvode", "exact"]] = None,
    constant_properties: bool = False,
) -> dict[str, Any]:
    """Fits keys of ``design`` to measured data, as ``etact fit`` (the etact-fit library).

    ``design`` is the base :class:`Design` (or a dict or the path of a parameter file);
    the ``free`` keys are set on it, everything else stays. ``data`` is one data set or
    a list of them, each a pandas DataFrame or the path of a CSV file, with columns
    named as in the CSV files, in SI units:

    - an axis: ``time_s`` (a transient under the design's drive), ``voltage_V`` or
      ``current_A`` (a quasi-static curve: the steady state at each drive) or
      ``frequency_Hz`` (the frequency response of ``frequency_output`` under
      ``frequency_drive``, "small-signal" or "ac");
    - the outputs measured: those of :meth:`Design.simulate` (``displacement_m``,
      ``force_N``, ``beam_mean_rise_K``, ``resistance_ohm``, …), for a quasi-static
      curve also ``power_W`` and the other of ``voltage_V``/``current_A``, for a
      frequency response ``magnitude`` and ``phase_deg``;
    - optionally ``sigma_<column>``, the standard uncertainty of each value (columns
      without are weighted by their RMS, and the covariance by χ²/dof).

    A DataFrame is read as its CSV (its index too if named as an axis column); the
    ``phase`` column of :meth:`Design.simulate` is read past.

    ``free`` is a list of dotted keys (``["material.thermal_conductivity"]``), each
    searched within a decade either side of the design's value, or a dict key →
    ``(lo, hi)`` bounds or None. Any continuous number of the parameter file can be
    free. The fit is a weighted Levenberg–Marquardt from ``starts`` starts (the
    design's values, then Sobol points within the bounds), with the GIL released.

    Returns a dict with the keys of ``etact fit --format json``: ``parameters`` keyed by
    the key (``value``, ``std_error``, ``ci95``, ``start``, ``bounds``, ``scale``),
    ``free``, ``correlation`` (in the order of ``free``), ``chi2_per_dof``,
    ``residual_rms``, ``converged``, ``uncertainties``, ``points``, ``dof``,
    ``evaluations``, ``starts``, ``warnings`` and ``datasets``; and ``params``, the
    fitted design's parameters (``Design.from_dict(result["params"])``), and
    ``frames``, one pandas DataFrame per data set (a dict of NumPy arrays without
    pandas) with the axis and, per output, ``<name>`` (the data) and ``<name>_model``
    (the fitted model). The fit's warnings (keys not separately identifiable, at
    their bounds, a χ² far from its expectation, a likely unit slip) are also emitted
    as :class:`EtactWarning`.

    ``solver``, ``mechanics`` and the solver options are those of :meth:`Design.summary`
    (``mechanics="frame"`` also gives a frequency response the frame's inertia).

    Raises ``ValueError`` with the library's message for bad input (an unknown key,
    bad bounds, a data set without an axis column, a repeated time, an unknown
    column), and :class:`ComputationError` if the model fails or no start converges.
    """
    if not isinstance(design, Design):
        if isinstance(design, (str, os.PathLike)):
            design = Design.from_file(design)
        else:
            design = Design.from_dict(design)
    single = not isinstance(data, (list, tuple))
    items = [data] if single else list(data)
    sources = [
        _data_source(item, "data" if single else f"data[{i}]") for i, item in enumerate(items)
    ]
    result = _fit_result(
        design,
        sources,
        _free_keys(free),
        solver,
        mechanics,
        starts=starts,
        frequency_output=frequency_output,
        frequency_drive=frequency_drive,
        shuttle_expansion=shuttle_expansion,
        tolerance=tolerance,
        cells_per_beam=cells_per_beam,
        rtol=rtol,
        atol=atol,
        integrator=integrator,
        constant_properties=constant_properties,
    )
    for w in result["warnings"]:
        warnings.warn(w, EtactWarning, stacklevel=2)
    try:
        import pandas  # type: ignore[import-untyped, unused-ignore]
    except ImportError:
        pandas = None
    result["frames"] = [_frame(d, pandas) for d in result["datasets"]]
    return result
