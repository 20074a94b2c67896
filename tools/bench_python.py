#!/usr/bin/env python3
"""The cost of a controller and of a detector written in Python, against the
C++ ones, in the same runs (pregrasp with ArUco on rendered images, 25 Hz),
configurations interleaved over rounds; medians.  A benchmark, not a test.

    PYTHONPATH=build/python /usr/bin/python3 tools/bench_python.py [--seconds S] [--rounds N] [--plugin LIB]

--plugin: the C++ plain-PBVS plugin (build/tests/libtest_plain_pbvs.so), the
same law as the Python one (examples/python/plain_pbvs.py): their difference
is what Python adds per control cycle.
"""
import argparse
import os
import statistics
import sys

import reemvs

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "examples", "python"))
from opencv_detector import OpenCvAruco  # noqa: E402
from plain_pbvs import PlainPbvs  # noqa: E402


class HandOver(reemvs.Detector):
    """Finds nothing: the cost of handing an image to Python and an answer back."""

    def detect(self, image, stamp):
        return {"hand": None, "object": None}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--plugin", default=os.path.join(ROOT, "build", "tests", "libtest_plain_pbvs.so"))
    a = ap.parse_args()
    configs = {
        "C++ plain PBVS (plugin)": dict(controller=a.plugin),
        "Python plain PBVS": dict(controller=PlainPbvs()),
        "built-in ArUco": dict(),
        "Python hand-over only": dict(detector=HandOver()),
        "Python OpenCV ArUco": dict(detector=OpenCvAruco()),
    }
    per = {k: [] for k in configs}
    for _ in range(a.rounds):
        for name, kw in configs.items():
            r = reemvs.run(reemvs.data_path("scenarios/pregrasp.yaml"), perception="aruco", duration=a.seconds, **kw)
            m = r.metrics
            st, sim = m["stage_time_s"], m["sim_time_s"]
            cycles = len(r.trace["time"]) / sim  # control cycles per simulated second
            per[name].append({"control_ms": 1e3 * st["control"] / cycles, "detection_ms": 1e3 * st["detection"] * sim / m["frames"],
                              "wall_per_sim_s": m["wall_time_s"] / sim, "cycles_per_s": cycles})
    med = {k: {q: statistics.median(x[q] for x in v) for q in v[0]} for k, v in per.items()}
    print(f"pregrasp, ArUco, {a.seconds:g} s simulated, {a.rounds} interleaved rounds, medians")
    for k, v in med.items():
        print(f"  {k:26s} control {v['control_ms']:.3f} ms/cycle  detection {v['detection_ms']:.3f} ms/frame  "
              f"wall {v['wall_per_sim_s']:.3f} s per simulated s")
    c, p = med["C++ plain PBVS (plugin)"], med["Python plain PBVS"]
    added = (p["control_ms"] - c["control_ms"]) * p["cycles_per_s"] / 1e3  # wall s per simulated s
    print(f"a Python controller adds {p['control_ms'] - c['control_ms']:.3f} ms per cycle at {p['cycles_per_s']:.0f} Hz: "
          f"{100 * added / c['wall_per_sim_s']:.1f} % of the C++ controller's run wall time (the runs' own walls: "
          f"{c['wall_per_sim_s']:.3f} and {p['wall_per_sim_s']:.3f} s per simulated s, within their noise)")
    b, h, o = med["built-in ArUco"], med["Python hand-over only"], med["Python OpenCV ArUco"]
    print(f"a Python detector's hand-over costs {h['detection_ms']:.3f} ms per frame; OpenCV's ArUco from Python "
          f"{o['detection_ms']:.3f} ms per frame against the built-in's {b['detection_ms']:.3f} ms")


if __name__ == "__main__":
    main()
