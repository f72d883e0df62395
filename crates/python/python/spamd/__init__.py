"""spamd from Python: the design-optimisation engine for single-tether
submerged spherical wave energy converters (Meng et al. 2018).

* :func:`hydro` - multipole coefficients of a submerged sphere as an
  ``xarray.Dataset`` in Capytaine's layout (for WecOptTool's
  ``WEC.from_bem``; Capytaine's exp(-i omega t) convention).
* :func:`evaluate` - one PTO design (K, B, L) in a regular wave or a sea
  state, against the limits: the dict of ``spamd evaluate --json``.
* :func:`optimise` - the best passive design under the limits: the dict of
  ``spamd optimise --json``.
* :func:`run_study` - a study file (or dict) run by the study engine into
  an output folder; its records as a ``pandas.DataFrame`` and an
  ``xarray.Dataset`` over the swept parameters and frequencies.

Every key carries its unit (``power_w``, ``tether_length_m``); every field
is defined in the project's docs/OUTPUTS.md. Inside spamd phasors use
exp(+j omega t) (records give complex numbers as ``[re, im]``); only
:func:`hydro`'s dataset is in Capytaine's exp(-i omega t). Bad input raises
:class:`SpamdError` (a ``ValueError``) with ``field``, ``value`` and
``rule``. The computations release the GIL.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import _native
from ._errors import SpamdError, SpamdFailure
from ._results import Results

__all__ = [
    "SpamdError",
    "SpamdFailure",
    "Results",
    "hydro",
    "evaluate",
    "optimise",
    "run_study",
    "__version__",
]

__version__: str = _native.__version__

Buoy = Union[str, Mapping[str, Any], None]
#: A sea state's spectrum: a shape's name, a pandas Series of densities
#: indexed by frequency, or a (frequency, density) pair of sequences.
Spectrum = Union[str, Any, Tuple[Sequence[float], Sequence[float]], None]


def _dataset(raw: Mapping[str, Any]) -> "xarray.Dataset":  # noqa: F821
    """An ``xarray.Dataset`` from the extension's labelled dataset: each
    variable reshaped (row-major) over its dimensions, complex values
    joined from their real and imaginary parts, coordinates apart from data
    variables. No knowledge of any layout: that is defined once, in Rust."""
    import numpy as np
    import xarray as xr

    sizes = dict(raw["dimensions"])
    coords: Dict[str, Any] = {}
    data: Dict[str, Any] = {}
    for v in raw["variables"]:
        dims = tuple(v["dimensions"])
        shape = tuple(sizes[d] for d in dims)
        kind = v["kind"]
        if kind == "complex":
            re, im = v["values"]
            values = np.asarray(re, dtype=float) + 1j * np.asarray(im, dtype=float)
        elif kind == "real":
            values = np.asarray(v["values"], dtype=float)
        else:
            values = np.asarray(v["values"], dtype=str)
        variable = xr.Variable(dims, values.reshape(shape), attrs=dict(v["attributes"]))
        (coords if v["coordinate"] else data)[v["name"]] = variable
    return xr.Dataset(data_vars=data, coords=coords, attrs=dict(raw["attributes"]))


def hydro(
    radius_m: float,
    centre_depth_m: Optional[float] = None,
    submergence_m: Optional[float] = None,
    water_depth_m: float = math.inf,
    omega_rad_s: Sequence[float] = (0.5,),
    rho_kg_m3: float = 1025.0,
    g_m_s2: float = 9.81,
    rel_tol: float = 1e-8,
) -> "xarray.Dataset":  # noqa: F821
    """Hydrodynamic coefficients of a submerged sphere by the multipole
    method, as an ``xarray.Dataset`` in Capytaine's layout.

    Args:
        radius_m: sphere radius, m.
        centre_depth_m: depth of the centre below the still surface, m.
        submergence_m: depth of the top of the sphere, m (the centre is
            ``submergence_m + radius_m`` deep). Give exactly one of the two.
        water_depth_m: water depth, m; ``math.inf`` for deep water.
        omega_rad_s: wave frequencies, rad/s.
        rho_kg_m3: water density, kg/m^3.
        g_m_s2: gravitational acceleration, m/s^2.
        rel_tol: target relative accuracy of the multipole truncation.

    Returns:
        The dataset (added mass, radiation damping, Froude-Krylov and
        diffraction forces in Capytaine's exp(-i omega t) convention, with
        Capytaine's coordinates); write it with
        ``capytaine.io.xarray.export_dataset`` or pass it to
        ``wecopttool.WEC.from_bem``.

    Raises:
        SpamdError: a value breaks a rule (``field``, ``value``, ``rule``).
    """
    raw = _native.hydro_dataset(
        float(radius_m),
        None if centre_depth_m is None else float(centre_depth_m),
        None if submergence_m is None else float(submergence_m),
        float(water_depth_m),
        [float(w) for w in omega_rad_s],
        float(rho_kg_m3),
        float(g_m_s2),
        float(rel_tol),
    )
    return _dataset(raw)


def _given(**kwargs: Any) -> Dict[str, Any]:
    """The keywords that were given (None means 'not given')."""
    return {k: v for k, v in kwargs.items() if v is not None}


def _spectrum(
    spectrum: Any, frequency_unit: Optional[str], density_unit: Optional[str]
) -> Dict[str, Any]:
    """The native keywords of ``spectrum``: a shape's name, or a table (a
    pandas Series indexed by frequency, or a (frequency, density) pair of
    sequences) with its stated units."""
    if spectrum is None or isinstance(spectrum, str):
        return _given(spectrum=spectrum, frequency_unit=frequency_unit, density_unit=density_unit)
    if hasattr(spectrum, "index") and hasattr(spectrum, "to_numpy"):
        frequency = [float(f) for f in spectrum.index]
        density = [float(d) for d in spectrum.to_numpy()]
    else:
        try:
            frequency_values, density_values = spectrum
        except (TypeError, ValueError):
            rule = 'must be "jonswap", "pierson_moskowitz", a pandas Series indexed by frequency, or a (frequency, density) pair'
            given = type(spectrum).__name__
            raise SpamdError(f"spectrum: {rule}, got {given}", "spectrum", given, rule) from None
        frequency = [float(f) for f in frequency_values]
        density = [float(d) for d in density_values]
    return _given(
        spectrum="table",
        spectrum_frequency=frequency,
        spectrum_density=density,
        frequency_unit=frequency_unit,
        density_unit=density_unit,
    )


def evaluate(
    pto_stiffness_n_m: float,
    pto_damping_n_s_m: float,
    tether_length_m: float,
    *,
    omega_rad_s: Optional[float] = None,
    wave_amplitude_m: Optional[float] = None,
    spectrum: Spectrum = None,
    frequency_unit: Optional[str] = None,
    density_unit: Optional[str] = None,
    hs_m: Optional[float] = None,
    tp_s: Optional[float] = None,
    gamma: Optional[float] = None,
    exposure_s: Optional[float] = None,
    significant: bool = False,
    quadrature_rel_tol: Optional[float] = None,
    bins_at_rad_s: Optional[Sequence[float]] = None,
    buoy: Buoy = None,
    drag: Optional[str] = None,
    depth_factor: Optional[str] = None,
    hydro_rel_tol: Optional[float] = None,
    admissibility: bool = True,
    max_stroke_m: Optional[float] = None,
    max_heave_m: Optional[float] = None,
    max_pitch_deg: Optional[float] = None,
    max_surge_m: Optional[float] = None,
    max_pto_force_n: Optional[float] = None,
    taut_margin_n: Optional[float] = None,
    surface_margin_m: Optional[float] = None,
    bed_margin_m: Optional[float] = None,
) -> Dict[str, Any]:
    """One design (K, B, L) in a regular wave or a sea state, checked
    against the limits; what ``spamd evaluate --json`` prints.

    Args:
        pto_stiffness_n_m: PTO spring stiffness K, N/m (negative: reactive).
        pto_damping_n_s_m: PTO damping B, N s/m (>= 0).
        tether_length_m: nominal tether length L, m.
        omega_rad_s: a regular wave's frequency, rad/s ...
        wave_amplitude_m: ... and amplitude, m (default 0.1).
        spectrum: ... or a sea state: ``"jonswap"`` or
            ``"pierson_moskowitz"``, with ``hs_m`` (m) and ``tp_s`` (peak
            period, s), ``gamma`` (JONSWAP, default 3.3); or a tabulated
            spectrum (a measured one, MHKiT's or wavespectra's): a pandas
            Series of densities indexed by frequency, or a (frequency,
            density) pair of sequences, with
        frequency_unit: ``"hz"`` or ``"rad_s"`` and
        density_unit: ``"m2_per_hz"`` or ``"m2_s_per_rad"`` (stated, never
            guessed; docs/SPEC.md 10.1: frequencies increasing, at most
            100 rad/s, densities >= 0).
        exposure_s: limits held as the most probable maximum over this many
            seconds (default 10800), or ``significant=True`` for 2 sigma.
        quadrature_rel_tol: target error of the spectral integrals (1e-3).
        bins_at_rad_s: bin the spectrum at these frequencies instead (as a
            study's ``study_frequencies`` quadrature does).
        buoy: ``"spamd"`` (default), ``"generic"``, or a study's buoy object
            (``{"preset": "spamd", "radius_m": 6, "submergence_m": 4}``).
        drag: ``"amplitude"`` (default), ``"lorentz"``, ``"off"``; in a sea
            state ``"stochastic"`` (default) or ``"off"``.
        depth_factor: ``"group_velocity"`` (default) or ``"paper"``.
        hydro_rel_tol: multipole accuracy (1e-8).
        admissibility: hold the design to physical admissibility (hull under
            the surface and off the bed, tether taut; default True) with
            margins ``taut_margin_n``, ``surface_margin_m``,
            ``bed_margin_m`` (default 0).
        max_stroke_m, max_heave_m, max_pitch_deg, max_surge_m,
            max_pto_force_n: engineering limits (amplitudes; opt-in).

    Returns:
        The record: response phasors (``[re, im]``, exp(+j omega t)),
        power and its split, RCW, modes, ``admissible``, ``violated`` and
        ``limit_checks`` (docs/OUTPUTS.md sections 4 and 10); in a sea state
        the mean power and 4-sigma ``*_significant_*`` statistics.

    Raises:
        SpamdError: a value breaks a rule (``field``, ``value``, ``rule``).
    """
    kwargs = _given(
        pto_stiffness_n_m=pto_stiffness_n_m,
        pto_damping_n_s_m=pto_damping_n_s_m,
        tether_length_m=tether_length_m,
        omega_rad_s=omega_rad_s,
        wave_amplitude_m=wave_amplitude_m,
        hs_m=hs_m,
        tp_s=tp_s,
        gamma=gamma,
        exposure_s=exposure_s,
        significant=significant,
        quadrature_rel_tol=quadrature_rel_tol,
        bins_at_rad_s=None if bins_at_rad_s is None else list(bins_at_rad_s),
        buoy=buoy,
        drag=drag,
        depth_factor=depth_factor,
        hydro_rel_tol=hydro_rel_tol,
        admissibility=admissibility,
        max_stroke_m=max_stroke_m,
        max_heave_m=max_heave_m,
        max_pitch_deg=max_pitch_deg,
        max_surge_m=max_surge_m,
        max_pto_force_n=max_pto_force_n,
        taut_margin_n=taut_margin_n,
        surface_margin_m=surface_margin_m,
        bed_margin_m=bed_margin_m,
    )
    kwargs.update(_spectrum(spectrum, frequency_unit, density_unit))
    return _native.evaluate(kwargs)


def optimise(
    *,
    omega_rad_s: Optional[float] = None,
    wave_amplitude_m: Optional[float] = None,
    spectrum: Spectrum = None,
    frequency_unit: Optional[str] = None,
    density_unit: Optional[str] = None,
    hs_m: Optional[float] = None,
    tp_s: Optional[float] = None,
    gamma: Optional[float] = None,
    exposure_s: Optional[float] = None,
    significant: bool = False,
    quadrature_rel_tol: Optional[float] = None,
    bounds: bool = False,
    buoy: Buoy = None,
    tether_length_m: Optional[float] = None,
    tether_range_m: Optional[Tuple[float, float]] = None,
    method: Optional[str] = None,
    drag: Optional[str] = None,
    depth_factor: Optional[str] = None,
    hydro_rel_tol: Optional[float] = None,
    admissibility: bool = True,
    max_stroke_m: Optional[float] = None,
    max_heave_m: Optional[float] = None,
    max_pitch_deg: Optional[float] = None,
    max_surge_m: Optional[float] = None,
    max_pto_force_n: Optional[float] = None,
    taut_margin_n: Optional[float] = None,
    surface_margin_m: Optional[float] = None,
    bed_margin_m: Optional[float] = None,
) -> Dict[str, Any]:
    """The globally optimal passive PTO (K >= 0, B >= 0) and tether length
    under the limits, in a regular wave or a sea state; what ``spamd
    optimise --json`` prints.

    Args:
        omega_rad_s, wave_amplitude_m, spectrum, frequency_unit,
            density_unit, hs_m, tp_s, gamma,
            exposure_s, significant, quadrature_rel_tol, buoy, drag,
            depth_factor, hydro_rel_tol, admissibility, max_*, *_margin_*:
            as in :func:`evaluate`.
        bounds: in a sea state, also the reactive and any-force bounds
            under the same limits (cone programs; seconds).
        tether_length_m: hold L fixed, m; or
        tether_range_m: search L in (min, max), m (default r to 9 r, clipped
            to the room under the buoy).
        method: local refinement, ``"newton"`` (default), ``"nelder_mead"``
            or ``"lbfgs"``.

    Returns:
        The record: the headline design (the best meeting the limits) with
        ``power_w``, ``rcw``, amplitudes, ``limit_checks``, the
        ``unconstrained`` optimum beside it and, with limits, the bounds
        (docs/OUTPUTS.md section 10).

    Raises:
        SpamdError: a value breaks a rule (``field``, ``value``, ``rule``).
    """
    kwargs = _given(
        omega_rad_s=omega_rad_s,
        wave_amplitude_m=wave_amplitude_m,
        hs_m=hs_m,
        tp_s=tp_s,
        gamma=gamma,
        exposure_s=exposure_s,
        significant=significant,
        quadrature_rel_tol=quadrature_rel_tol,
        bounds=bounds,
        buoy=buoy,
        tether_length_m=tether_length_m,
        tether_range_m=None if tether_range_m is None else list(tether_range_m),
        method=method,
        drag=drag,
        depth_factor=depth_factor,
        hydro_rel_tol=hydro_rel_tol,
        admissibility=admissibility,
        max_stroke_m=max_stroke_m,
        max_heave_m=max_heave_m,
        max_pitch_deg=max_pitch_deg,
        max_surge_m=max_surge_m,
        max_pto_force_n=max_pto_force_n,
        taut_margin_n=taut_margin_n,
        surface_margin_m=surface_margin_m,
        bed_margin_m=bed_margin_m,
    )
    kwargs.update(_spectrum(spectrum, frequency_unit, density_unit))
    return _native.optimise(kwargs)


def run_study(
    study: Union[str, "os.PathLike[str]", Mapping[str, Any]],
    out: Union[str, "os.PathLike[str]", None] = None,
    threads: Optional[int] = None,
    force: bool = False,
    resume: bool = False,
    quiet: bool = False,
) -> Results:
    """Runs a study through spamd's study engine (as ``spamd run``) and
    returns its results.

    Progress is a line on stderr. Ctrl-C stops the run cleanly: the cases
    in flight finish, the folder stays resumable (``resume=True``) and
    ``KeyboardInterrupt`` is raised.

    Args:
        study: a study file's path, or the study as a dict (the file's JSON).
        out: the output folder (default ``out/<file stem>``, or
            ``out/<name>`` for a dict).
        threads: worker threads (default: all cores).
        force: overwrite a spamd run already in ``out``.
        resume: continue an interrupted run in ``out``.
        quiet: no progress output.

    Returns:
        :class:`Results` over the run folder: ``.frame`` (a DataFrame of
        ``results.csv``), ``.records``, ``.summary``, ``.to_xarray()``.

    Raises:
        SpamdError: the study breaks a rule (``field`` is its JSON path).
        SpamdFailure: the folder cannot be used, or I/O failed.
        KeyboardInterrupt: Ctrl-C (the folder is kept, resumable).
    """
    if isinstance(study, Mapping):
        try:
            text = json.dumps(study, allow_nan=False)
        except ValueError as e:
            raise SpamdError(f"study: {e}", "study", None, "must be JSON (no NaN or infinity)") from None
        file = "<study dict>"
        stem = str(study.get("name") or "study")
    else:
        path = Path(study)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as e:
            raise SpamdError(f"{path}: {e}", "study", str(path), "must be a readable study file") from None
        file = str(path)
        stem = path.stem
    out_dir = Path(out) if out is not None else Path("out") / stem
    report = _native.run_study(
        text, file, str(out_dir), threads=threads, force=force, resume=resume, quiet=quiet
    )
    return Results(out_dir, report)
