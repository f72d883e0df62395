"""Type stubs of spamd._native, the Rust extension module. Users call the
wrappers in spamd (same names, keyword arguments and docstrings); these
take the wrappers' keyword dicts."""

from typing import Any, Dict, List, Optional, Tuple, Union

__version__: str

def evaluate(kwargs: Dict[str, Any]) -> Dict[str, Any]:
    """One design in a regular wave or a sea state (spamd.evaluate's keywords)."""

def optimise(kwargs: Dict[str, Any]) -> Dict[str, Any]:
    """The best passive design under the limits (spamd.optimise's keywords)."""

def hydro_dataset(
    radius_m: float,
    centre_depth_m: Optional[float],
    submergence_m: Optional[float],
    water_depth_m: float,
    omega_rad_s: List[float],
    rho_kg_m3: float,
    g_m_s2: float,
    rel_tol: float,
) -> Dict[str, Any]:
    """Multipole coefficients as a labelled dataset: {"dimensions": [(name,
    size)], "variables": [{"name", "dimensions", "kind", "values",
    "attributes", "coordinate"}], "attributes": {...}}."""

def run_study(
    text: str,
    file: str,
    out: str,
    threads: Optional[int] = None,
    force: bool = False,
    resume: bool = False,
    quiet: bool = False,
) -> Dict[str, Union[int, bool, str, List[str]]]:
    """Runs a study's text into `out`; returns the run's report."""
