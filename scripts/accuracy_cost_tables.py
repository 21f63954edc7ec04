#!/usr/bin/env python3
"""Fill the tables of docs/accuracy-cost.md from the studies' CSV files (docs/studies/*/results.csv).

Each table stands between the markers <!-- NAME --> and <!-- /NAME --> and is replaced in place;
run by scripts/studies.sh after the studies, or alone: python3 scripts/accuracy_cost_tables.py
"""
import csv
import math
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "accuracy-cost.md"


def rows(study):
    path = ROOT / "docs" / "studies" / study / "results.csv"
    if not path.exists():
        return None
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(v, kind="g"):
    if v in ("", None):
        return "-"
    x = float(v)
    if kind == "pct":
        return f"{100 * x:+.1f} %"
    if kind == "exp":
        return f"{x:.2e}"
    if kind == "drift":
        return f"{x:+.1e}"
    if kind == "int":
        return f"{x:.0f}"
    if kind == "s":
        return f"{x:.1f}" if x >= 1 else f"{x:.2f}"
    if x == 0:
        return "0"
    digits = max(0, 3 - int(math.floor(math.log10(abs(x)))))
    return f"{x:.{digits}f}"


def table(data, cols, groups=None):
    heads = [c[0] for c in cols]
    out = ["| " + " | ".join(heads) + " |", "|" + "---|" * len(heads)]
    for r in data:
        if groups and r["group"] not in groups:
            continue
        cells = []
        for _, key, kind in cols:
            if key == "case":
                cells.append(r["case"] if r["status"] == "completed" else f"{r['case']} (**{r['status']}**)")
            elif key == "group":
                cells.append(r["group"])
            else:
                cells.append(num(r.get(key, ""), kind))
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


TAYLOR = [
    ("steps", "steps", "int"),
    ("pair interactions", "pair_interactions", "exp"),
    ("wall (s)", "wall_seconds", "s"),
    ("energy drift", "energy_drift", "drift"),
    ("L1/L0", "length_ratio", "g"),
    ("R1/R0", "radius_ratio", "g"),
    ("L1/L0 error", "error_length_ratio", "pct"),
    ("R1/R0 error", "error_radius_ratio", "pct"),
]


def tables():
    out = {}
    t3 = rows("table3")
    if t3:
        out["table3"] = table(t3, [("material", "group", ""), ("case", "case", "")] + TAYLOR)
    report = ROOT / "docs" / "studies" / "table3" / "report.md"
    if report.exists():
        # The comparison tables of the report, as written by sph study.
        parts = re.findall(r"### (Table 4[^\n]*)\n\n(\|.*?)\n\n", report.read_text(), re.S)
        out["table4"] = "\n\n".join(f"{title}:\n\n{body}" for title, body in parts)
    kn = rows("knobs")
    if kn:
        out["knobs"] = table(kn, [("knob", "group", ""), ("case", "case", "")] + TAYLOR)
    ef = rows("effects")
    if ef:
        out["effects"] = table(
            ef,
            [
                ("case", "case", ""),
                ("pair interactions", "pair_interactions", "exp"),
                ("s/step", "seconds_per_step", "g"),
                ("force pass s/step", "force_pass_seconds_per_step", "g"),
                ("neighbours s/step", "neighbours_seconds_per_step", "g"),
                ("EOS and ghosts s/step", "eos_and_ghosts_seconds_per_step", "g"),
                ("rates s/step", "rates_seconds_per_step", "g"),
                ("integrate s/step", "integrate_seconds_per_step", "g"),
                ("rebuilds", "neighbour_rebuilds", "int"),
            ],
        )
    cv = rows("convergence")
    if cv:
        out["convergence-taylor"] = table(
            cv,
            [("bar", "group", ""), ("case", "case", ""), ("particles", "particles", "int")]
            + TAYLOR
            + [("L1/L0 vs finest", "vs_finest_length_ratio", "pct"), ("R1/R0 vs finest", "vs_finest_radius_ratio", "pct")],
            groups={"iron", "copper"},
        )
        out["convergence-impact"] = table(
            cv,
            [
                ("case", "case", ""),
                ("particles", "particles", "int"),
                ("steps", "steps", "int"),
                ("pair interactions", "pair_interactions", "exp"),
                ("wall (s)", "wall_seconds", "s"),
                ("energy drift", "energy_drift", "drift"),
                ("crater (mm)", "crater_diameter_mm", "g"),
                ("l (mm)", "debris_length_mm", "g"),
                ("w (mm)", "debris_width_mm", "g"),
                ("l/w", "debris_ratio", "g"),
                ("crater vs finest", "vs_finest_crater_diameter_mm", "pct"),
                ("l/w vs finest", "vs_finest_debris_ratio", "pct"),
            ],
            groups={"impact"},
        )
    return out


def main():
    text = DOC.read_text()
    for name, body in tables().items():
        pat = re.compile(rf"(<!-- {re.escape(name)} -->\n)(?:.*?\n)?(<!-- /{re.escape(name)} -->)", re.S)
        if not pat.search(text):
            print(f"accuracy_cost_tables: no markers for {name} in {DOC}", file=sys.stderr)
            continue
        text = pat.sub(lambda m: m.group(1) + body + "\n" + m.group(2), text)
    DOC.write_text(text)
    print(f"{DOC} tables updated")


if __name__ == "__main__":
    main()
