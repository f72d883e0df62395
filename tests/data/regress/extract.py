#!/usr/bin/env python3
"""Writes the golden files of tests/regress.rs from a baseline run.

The files in this folder were made by this script from a baseline run of
commit 0eb4127 (the issue-16 optimisers; the previous baseline, fd15932, put
optima that are flat in L or K elsewhere within their flatness, see
tests/regress_optimum.rs for the 1e-6 check against the optimisers before
the rewrite): every shipped study, with the settings of `previous_settings`
in tests/regress.rs, run with that commit's binary as
`spamd run STUDY --out BASELINE/<paper|examples>-<name>`.

    python3 tests/data/regress/extract.py [BASELINE]   # default /tmp/bl

Writes one `<paper|examples>-<name>.json` per study (design-sweep-1000 is left
out: too slow for CI). Each holds, per case (keyed by its `case` index), the
fields below that the record has, nested `generic` fields as `generic.<field>`,
and per summary variant (keyed by its `variant` index) its annual energy and
band means. Numbers are the full f64s (Python's repr round-trips exactly).
"""

import json
import pathlib
import sys

COMMIT = "0eb4127"
SKIP = {"examples-design-sweep-1000", "examples-power-vs-heave-limit", "examples-site-annual-energy-limits"}

CASE_FIELDS = [
    "power_w", "rcw", "q", "regime",
    "added_mass_surge_kg", "added_mass_heave_kg",
    "damping_surge_n_s_m", "damping_heave_n_s_m",
    "excitation_surge_n_m", "excitation_heave_n_m",
    "natural_frequencies_rad_s",
    # sea-state records
    "capture_width_ratio", "rcw", "power_ratio_vs_generic",
    # time_domain_check records
    "td_power_w", "fd_power_w", "power_ratio",
]
SUMMARY_FIELDS = [
    "annual.annual_energy_mwh", "generic.annual.annual_energy_mwh",
    "band_mean_rcw", "band_mean_q",
]


def get(obj, path):
    for key in path.split("."):
        if not isinstance(obj, dict) or key not in obj:
            return None, False
        obj = obj[key]
    return obj, True


def pick(obj, paths):
    out = {}
    for p in paths:
        v, ok = get(obj, p)
        if ok:
            out[p] = v
    return out


def main():
    baseline = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/bl")
    here = pathlib.Path(__file__).resolve().parent
    repo = here.parents[2]
    case_paths = CASE_FIELDS + ["generic." + f for f in CASE_FIELDS]
    for group in ("paper", "examples"):
        for study in sorted((repo / "studies" / group).glob("*.json")):
            name = f"{group}-{study.stem}"
            if name in SKIP:
                continue
            run = baseline / name
            cases = {}
            for line in (run / "results.jsonl").read_text().splitlines():
                rec = json.loads(line)
                cases[rec["case"]] = pick(rec, case_paths)
            summary = json.loads((run / "summary.json").read_text())
            variants = {}
            for v in summary.get("variants", []):
                fields = pick(v, SUMMARY_FIELDS)
                if fields:
                    variants[v["variant"]] = fields
            dump = lambda o: json.dumps(o, separators=(",", ":"))
            lines = [
                "{",
                f'"study":{dump(f"studies/{group}/{study.name}")},',
                f'"baseline_commit":{dump(COMMIT)},',
                '"cases":{',
                ",\n".join(f'"{c}":{dump(cases[c])}' for c in sorted(cases)),
                "},",
                '"summary":{',
                ",\n".join(f'"{k}":{dump(variants[k])}' for k in sorted(variants)),
                "}",
                "}",
            ]
            out = here / f"{name}.json"
            out.write_text("\n".join(lines) + "\n")
            json.loads(out.read_text())  # well-formed
            print(f"{out.name}: {len(cases)} cases, {len(variants)} summary variants")


if __name__ == "__main__":
    main()
