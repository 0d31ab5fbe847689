#!/usr/bin/env python3
"""Compares a run's summary.json with the stored rows of one stage of studies/thesis/expected.csv.

    compare_expected.py SUMMARY_JSON EXPECTED_CSV STAGE

Every row of STAGE (feature `section.key`) must match to 1e-6 relative; prints one line per row and
exits 1 on any difference or when the stage has no rows.
"""
import csv
import json
import sys

summary_path, expected_path, stage = sys.argv[1:]
summary = json.load(open(summary_path))
rows = [r for r in csv.DictReader(l for l in open(expected_path) if not l.startswith("#"))
        if r["stage"] == stage]
if not rows:
    sys.exit(f"FAIL: no stored {stage} rows")
bad = 0
for r in rows:
    section, key = r["feature"].split(".")
    got, want = summary[section][key], float(r["value"])
    ok = abs(got - want) <= 1e-6 * abs(want)
    print(f"{r['feature']}: {got:.10g} (stored {want:.10g}) {'ok' if ok else 'DIFFERS'}")
    bad += not ok
sys.exit(1 if bad else 0)
