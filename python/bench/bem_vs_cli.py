"""Bench (not a test): ``rc.bem`` against ``roughcontact static --solver bem`` on the same
1024^2 spectral load sweep, runs interleaved, each in its own process; wall time of the solve
(the ``seconds`` both report: the library's timer around the same solve), wall time of the
whole process, and peak resident memory (ru_maxrss of the child).

    python python/bench/bem_vs_cli.py [--grid 1024] [--repeats 5] [--bin target/release/roughcontact]

Run with the interpreter of a venv where the wheel (built with --release) is installed, and
the CLI's release binary. Prints a table and the medians; the machine load (1-minute load
average) before each run.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

SURFACE = {"grid": 1024, "hurst": 0.8, "rq": 1e-9, "seed": 1}
LOADS = [1e-6, 2e-6, 4e-6, 8e-6]

PY = """
import json, sys, time
t0 = time.perf_counter()
import roughcontact as rc
s = rc.spectral(grid={grid}, hurst={hurst}, rq={rq}, seed={seed})
t1 = time.perf_counter()
r = rc.bem(s, loads={loads}, fields={fields})
t2 = time.perf_counter()
print(json.dumps({{"seconds": float(r.seconds), "call": t2 - t1, "force": r.force.tolist(),
                  "approach": r.approach.tolist()}}))
"""


def child(cmd: list[str], cwd: str) -> tuple[float, int, str]:
    """Wall time, peak RSS (KiB, from wait4) and stdout of one child process."""
    t = time.perf_counter()
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        pid = os.posix_spawn(cmd[0], cmd, os.environ, file_actions=[
            (os.POSIX_SPAWN_DUP2, out.fileno(), 1), (os.POSIX_SPAWN_DUP2, err.fileno(), 2)])
        _, status, ru = os.wait4(pid, 0)
        wall = time.perf_counter() - t
        out.seek(0)
        err.seek(0)
        if os.waitstatus_to_exitcode(status) != 0:
            raise SystemExit(f"{cmd[0]} failed: {err.read()}")
        return wall, ru.ru_maxrss, out.read()


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--grid", type=int, default=1024)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--bin", default="target/release/roughcontact")
    ap.add_argument("--fields", default="[]", help="fields= of rc.bem (the CLI keeps none in its JSON)")
    a = ap.parse_args()
    s = dict(SURFACE, grid=a.grid)
    binary = str(Path(a.bin).resolve())
    cli = [binary, "static", "--solver", "bem", "--kind", "spectral", "--grid", str(s["grid"]),
           "--hurst", str(s["hurst"]), "--rq", str(s["rq"]), "--seed", str(s["seed"]),
           "--load", ",".join(str(x) for x in LOADS), "--json", "-o", "out"]
    py = [sys.executable, "-c", PY.format(loads=LOADS, fields=a.fields, **s)]
    rows: list[dict[str, float]] = []
    with tempfile.TemporaryDirectory() as work:
        for i in range(a.repeats):
            order = [("cli", cli), ("python", py)] if i % 2 == 0 else [("python", py), ("cli", cli)]
            for name, cmd in order:
                load = os.getloadavg()[0]
                wall, rss, out = child(cmd, work)
                v = json.loads(out)
                rows.append({"front": name, "seconds": v["seconds"], "wall": wall, "rss_mib": rss / 1024,
                             "load": load, "force0": (v["curve"][0]["force"] if name == "cli" else v["force"][0])})
                r = rows[-1]
                print(f"{i} {name:6} solve {r['seconds']:8.3f} s  process {wall:8.3f} s  "
                      f"peak {r['rss_mib']:8.1f} MiB  load {load:.2f}", flush=True)
    for key in ("seconds", "wall", "rss_mib"):
        c = statistics.median(r[key] for r in rows if r["front"] == "cli")
        p = statistics.median(r[key] for r in rows if r["front"] == "python")
        print(f"median {key:8}: cli {c:10.3f}  python {p:10.3f}  python/cli {p / c:.4f}")
    assert len({r["force0"] for r in rows}) == 1, "the two fronts gave different forces"


if __name__ == "__main__":
    main()
