"""Main job: a coarse run-up of the turbocharger model and its figures.

    python scripts/run_turbocharger.py                 # V1, coarse grids, 0.15 s run-up (CI)
    python scripts/run_turbocharger.py --level V4      # two-phase films + thrust bearing
    python scripts/run_turbocharger.py --full          # fine grids, 2 s run-up (hours)
    python scripts/run_turbocharger.py --full --resume # continue an interrupted long run

Writes ``results/turbocharger_<level>[_coarse].json/.f64`` (the run), the PNG figures and a
summary JSON in ``results/turbocharger_<level>[_coarse]_plots/``, and prints the timings.
The model and its assumed dimensions: ``models/turbocharger.py``.
"""
import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from models import turbocharger  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--level", default="V1", choices=sorted(turbocharger.LEVELS))
    ap.add_argument("--full", action="store_true", help="fine grids and the 2 s run-up")
    ap.add_argument("--run-up-time", type=float, default=None, help="s")
    ap.add_argument("--resume", action="store_true", help="continue from the checkpoint")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    coarse = not a.full
    r = turbocharger.compute(a.level, coarse=coarse, run_up_time=a.run_up_time,
                             checkpoint_period=None if coarse else 0.05, resume=a.resume,
                             progress=not a.no_progress)
    paths = turbocharger.plot(r)
    r["figures"] = {k: str(v) for k, v in paths.items()}
    print(json.dumps(r, indent=1, default=str))


if __name__ == "__main__":
    main()
