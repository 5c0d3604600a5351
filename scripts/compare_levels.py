"""Compare the turbocharger's bearing-model levels V1-V4 with the paper's Table 3.

Reads the run-up summaries that ``scripts/run_turbocharger.py`` writes
(``<results>/turbocharger_<level>[_coarse]_plots/turbocharger_<level>_summary.json``) and
prints, per level, the synchronous resonance and the start of oil whip (rotor speed over
the run-up's end speed) and the response frequency (sub-synchronous frequency over the
end speed's rotation frequency), next to the paper's values. Missing levels are listed as
missing. ``--json FILE`` also writes the table.

    python scripts/compare_levels.py [--results results] [--full] [--json out.json]

The model's dimensions are assumed (models/turbocharger.py): only the trend between the
levels, not the numbers, can be compared with the paper.
"""
import argparse
import json
from pathlib import Path

#: Paper Table 3 (sealing disk): synchronous resonance, start of oil whip, response
#: frequency, all as fractions of the maximum speed; None where the paper has "-".
PAPER_TABLE_3 = {
    "measurement": (0.24, 0.48, 0.16),
    "V1": (0.23, None, None),
    "V2": (0.23, 0.55, 0.15),
    "V3": (0.23, 0.66, 0.18),
    "V4": (0.23, 0.50, 0.15),
}
LABELS = {"V1": "half-Sommerfeld, no thrust bearing", "V2": "two-phase, no thrust bearing",
          "V3": "half-Sommerfeld, thrust bearing", "V4": "two-phase, thrust bearing"}


def read_level(results, level, coarse=True):
    """The summary dict of one level, or None if its run is missing."""
    stem = f"turbocharger_{level}" + ("_coarse" if coarse else "")
    p = Path(results) / f"{stem}_plots" / f"turbocharger_{level}_summary.json"
    if not p.exists():
        return None
    return json.loads(p.read_text())


def table(results="results", coarse=True):
    """Rows (level, label, ours (3 values or None), paper (3 values), status)."""
    rows = []
    for level in ("V1", "V2", "V3", "V4"):
        s = read_level(results, level, coarse)
        ours = None
        status = "missing"
        if s is not None:
            ours = (s.get("synchronous_resonance"), s.get("start_of_oil_whip"),
                    s.get("response_frequency"))
            status = s.get("status", "?")
        rows.append({"level": level, "label": LABELS[level], "ours": ours,
                     "paper": PAPER_TABLE_3[level], "status": status})
    return rows


def _fmt(v):
    return "  -  " if v is None or v != v else f"{v:5.2f}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results")
    ap.add_argument("--full", action="store_true", help="the fine-grid runs (--full)")
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    rows = table(a.results, coarse=not a.full)
    print("level  model                               sync. res.    oil-whip onset   "
          "response freq.   run")
    print("                                           ours paper    ours paper       "
          "ours paper")
    m = PAPER_TABLE_3["measurement"]
    print(f"meas.  {'measurement (paper)':35s} {'':5s} {_fmt(m[0])}   {'':5s} {_fmt(m[1])}"
          f"       {'':5s} {_fmt(m[2])}")
    for r in rows:
        o = r["ours"] or (None, None, None)
        p = r["paper"]
        print(f"{r['level']:6s} {r['label']:35s} {_fmt(o[0])} {_fmt(p[0])}   "
              f"{_fmt(o[1])} {_fmt(p[1])}       {_fmt(o[2])} {_fmt(p[2])}   {r['status']}")
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
