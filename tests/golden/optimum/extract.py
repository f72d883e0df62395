#!/usr/bin/env python3
"""Writes the golden optimum files of tests/regress_optimum.rs from runs.

The files in this folder were written by this script from runs of commit
4b5ba3070743377255907a07033c0bbb8ff25bcf (the optimiser before issue 16),
each study run as

    spamd run STUDY --out RUNS/<paper|examples>-<name> --threads 2 [--shard K/N]

with the shard of SHARDS below (the whole study otherwise), then

    python3 tests/golden/optimum/extract.py RUNS

Per case (keyed by its `case` index) it keeps the optimum powers and the
optimal design: see README.md in this folder for the fields, the rule that
leaves out parameters the power does not depend on, and the tolerances.
Numbers are the full f64s (Python's repr round-trips exactly).
"""

import json
import pathlib
import sys

COMMIT = "4b5ba3070743377255907a07033c0bbb8ff25bcf"

# Studies run on a deterministic subset of their cases (spamd's --shard
# K/N: the cases whose index is K - 1 modulo N), so that the test stays
# cheap. N is prime to the items per variant (30 frequencies, 30 sea
# states, 6 sea states) so that the subset spreads over designs, frequencies
# and sea states.
SHARDS = {
    "examples-design-sweep-1000": "1/37",
    "examples-site-annual-energy": "1/5",
    "examples-site-annual-energy-limits": "1/7",
}

# Studies without an optimum, and why (the test checks this list too).
NOT_COVERED = {
    "paper-hydro-coefficients": "hydro kind: coefficients, no optimum (tests/regress.rs)",
    "examples-hydro-deep-vs-finite": "hydro kind: coefficients, no optimum (tests/regress.rs)",
}

# Optimum powers, W (per case). `unconstrained.power_w` is the unconstrained
# optimum kept beside a constrained headline (frequency records);
# `unconstrained_power_w` the same in sea-state records.
POWERS = ["power_w", "unconstrained.power_w", "unconstrained_power_w"]
# The optimal design.
DESIGN = ["pto_stiffness_n_m", "pto_damping_n_s_m", "tether_length_m"]
UNCONSTRAINED_DESIGN = ["unconstrained." + f for f in DESIGN]
# Per summary variant.
SUMMARY = [
    "band_mean_power_w", "band_mean_rcw", "generic_band_mean_rcw",
    "annual.annual_energy_mwh", "generic.annual.annual_energy_mwh",
]


def get(obj, path):
    for key in path.split("."):
        if not isinstance(obj, dict) or key not in obj or obj[key] is None:
            return None
        obj = obj[key]
    return obj


def pick(rec, paths, out, prefix=""):
    for p in paths:
        v = get(rec, p)
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            out[prefix + p] = v


def case_fields(kind, rec):
    out = {}
    if kind == "evaluate":
        # A given design: its power only (the design is an input).
        pick(rec, ["power_w"], out)
    elif kind == "time_domain_check":
        # The frequency-domain optimum at the amplitude it was optimised at;
        # the other amplitudes evaluate that design, not an optimum.
        if rec.get("design") == "optimum" and rec["wave_amplitude_m"] == rec["optimum_at_amplitude_m"]:
            pick(rec, ["fd_power_w"] + DESIGN, out)
    else:
        fixed_length = kind == "tether_sweep"
        design = [f for f in DESIGN if not (fixed_length and f == "tether_length_m")]
        pick(rec, POWERS + design + UNCONSTRAINED_DESIGN, out)
        g = rec.get("generic")
        if isinstance(g, dict):
            # The generic buoy's power does not depend on L (Buoy::
            # power_independent_of_tether): its L is left out.
            pick(g, POWERS + ["pto_stiffness_n_m", "pto_damping_n_s_m"], out, "generic.")
    return out


def main():
    runs = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "/work/golden-runs")
    here = pathlib.Path(__file__).resolve().parent
    repo = here.parents[2]
    dump = lambda o: json.dumps(o, separators=(",", ":"))
    for group in ("paper", "examples"):
        for study in sorted((repo / "studies" / group).glob("*.json")):
            name = f"{group}-{study.stem}"
            if name in NOT_COVERED:
                continue
            run = runs / name
            manifest = json.loads((run / "manifest.json").read_text())
            shard = SHARDS.get(name)
            got = manifest["shard"] and f'{manifest["shard"]["index"]}/{manifest["shard"]["count"]}'
            assert manifest["state"] == "complete" and got == shard, (name, got, shard)
            kind = json.loads(study.read_text())["kind"]
            cases = {}
            for line in (run / "results.jsonl").read_text().splitlines():
                rec = json.loads(line)
                assert "error" not in rec, (name, rec["case"], rec["error"])
                fields = case_fields(kind, rec)
                if fields:
                    cases[rec["case"]] = fields
            summary = json.loads((run / "summary.json").read_text())
            variants = {}
            # A shard's summary digests only its own cases, checked above.
            for v in summary.get("variants", []) if shard is None else []:
                fields = {}
                pick(v, SUMMARY, fields)
                if fields:
                    variants[v["variant"]] = fields
            lines = [
                "{",
                f'"study":{dump(f"studies/{group}/{study.name}")},',
                f'"commit":{dump(COMMIT)},',
                f'"shard":{dump(shard)},',
                f'"planned_cases":{manifest["planned_cases"]},',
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
