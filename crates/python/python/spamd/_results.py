"""The results of a study run folder as pandas and xarray objects."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence

from ._errors import SpamdError

#: Prefix of a swept design parameter's column in results.csv.
PARAMETER_PREFIX = "parameters."


class Results:
    """A study's run folder: ``results.csv`` as a DataFrame (read by column
    name, never by position: the layout may gain or reorder columns),
    ``results.jsonl`` as records and ``summary.json``.

    Attributes:
        out: the run folder.
        report: what the run did (``planned``, ``reused``, ``computed``,
            ``failed``, ``interrupted``), when it was run from Python.
    """

    def __init__(self, out: "str | Path", report: Optional[Mapping[str, Any]] = None) -> None:
        self.out = Path(out)
        self.report = dict(report or {})
        self._frame = None

    def __repr__(self) -> str:
        return f"Results({str(self.out)!r}, {len(self.frame)} rows)"

    def __len__(self) -> int:
        return len(self.frame)

    @property
    def frame(self) -> "pandas.DataFrame":  # noqa: F821
        """``results.csv`` as a DataFrame: one row per row of the file
        (one per record, or per record and role where the file has a
        ``role`` column), columns by name (flattened keys such as
        ``displacement.heave.re``, ``parameters.buoy.radius_m``)."""
        if self._frame is None:
            import pandas as pd

            path = self.out / "results.csv"
            if not path.is_file():
                raise SpamdError(
                    f"{self.out}: no results.csv (is the run complete?)",
                    "out",
                    str(self.out),
                    "must be a complete spamd run folder",
                )
            self._frame = pd.read_csv(path, low_memory=False)
        return self._frame

    def to_dataframe(self) -> "pandas.DataFrame":  # noqa: F821
        """The same as :attr:`frame` (a copy)."""
        return self.frame.copy()

    @property
    def records(self) -> List[Dict[str, Any]]:
        """Every record of ``results.jsonl``, as dicts (nested, as written)."""
        with open(self.out / "results.jsonl", encoding="utf-8") as f:
            return [json.loads(line) for line in f if line.strip()]

    @property
    def summary(self) -> Dict[str, Any]:
        """``summary.json`` (docs/OUTPUTS.md)."""
        with open(self.out / "summary.json", encoding="utf-8") as f:
            return json.load(f)

    def dimensions(self) -> List[str]:
        """The columns :meth:`to_xarray` indexes by default: the swept
        design parameters (``parameters.*``), ``buoy`` when there are
        several, ``role`` when the file has one, then the per-case axis: the
        sea state (``hs_m``, ``period_s``) in a sea-state study, else
        ``omega_rad_s`` where the records have one."""
        frame = self.frame
        columns = list(frame.columns)
        dims = [c for c in columns if c.startswith(PARAMETER_PREFIX)]
        if "buoy" in columns and frame["buoy"].nunique() > 1:
            dims.append("buoy")
        if "role" in columns:
            dims.append("role")
        if "sea_state" in columns and {"hs_m", "period_s"} <= set(columns):
            dims += ["hs_m", "period_s"]
        elif "omega_rad_s" in columns:
            dims.append("omega_rad_s")
        return dims

    def to_xarray(self, dims: Optional[Sequence[str]] = None) -> "xarray.Dataset":  # noqa: F821
        """The results as an ``xarray.Dataset`` indexed by ``dims``
        (default :meth:`dimensions`; ``tether_length_m`` is added when the
        default does not identify each row, as in a tether sweep). A
        parameter's dimension drops its ``parameters.`` prefix
        (``buoy.radius_m``).

        Raises:
            SpamdError: the dimensions do not identify each row.
        """
        frame = self.frame
        chosen = list(dims) if dims is not None else self.dimensions()
        missing = [d for d in chosen if d not in frame.columns]
        if missing:
            raise SpamdError(
                f"dims: {missing} are not columns of results.csv",
                "dims",
                ", ".join(missing),
                "must be columns of results.csv",
            )
        indexed = frame.set_index(chosen) if chosen else frame
        if chosen and not indexed.index.is_unique and dims is None and "tether_length_m" in frame.columns:
            chosen = chosen + ["tether_length_m"]
            indexed = frame.set_index(chosen)
        if chosen and not indexed.index.is_unique:
            raise SpamdError(
                f"dims {chosen} do not identify each row of results.csv; pass dims=[...]",
                "dims",
                ", ".join(chosen),
                "must identify each row",
            )
        ds = indexed.to_xarray()
        renames = {d: d[len(PARAMETER_PREFIX):] for d in chosen if d.startswith(PARAMETER_PREFIX)}
        return ds.rename(renames) if renames else ds
