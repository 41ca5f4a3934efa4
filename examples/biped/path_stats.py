#!/usr/bin/env python3
"""Path figures of a biped trace (examples/biped/biped.dnd, docs/biped.md: ablations, circle).

Reads a `dyson run --trace` CSV with the signals x, y, phi, theta, psi, offset (and, for the
circle, marker_dx, marker_dy) and prints, per iteration, one line of key=value figures:
  duration     the last traced time (s)
  distance     the distance walked along the path (m): y for the straight path, the arc
               |circle_radius| x the angle turned around the marker for the circle
  max_offset   the largest |offset| from the path (m): sideways (straight), radial (circle)
  mean_offset  the mean |offset| (m)
  head_pp      the head's sideways sway over the window FROM-TO s: the mean over stepping
               cycles (1/0.75 s) of the peak-to-peak of the head's offset from the path in that
               cycle; the head is 0.72 m above the pelvis (biped.urdf), its offset
               offset + 0.72 (cos psi cos phi sin theta + sin psi sin phi) on the straight path
  body_pp      the same for the pelvis (offset)
  lean_pp      the same for the body's sideways lean theta (rad)
  window_pp    the head's peak-to-peak over the whole window (drift included)
  turned       the angle turned around the marker (rad, circle only), and laps = turned / 2 pi
Usage: path_stats.py TRACE [FROM TO] [--circle RADIUS]
"""
import csv
import math
import sys


def main():
    args = sys.argv[1:]
    radius = 0.0
    if "--circle" in args:
        i = args.index("--circle")
        radius = float(args[i + 1])
        del args[i : i + 2]
    path = args[0]
    start, end = (float(args[1]), float(args[2])) if len(args) >= 3 else (20.0, 60.0)
    runs = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            runs.setdefault(row.get("iteration", "1"), []).append(row)
    for iteration, rows in runs.items():
        t = [float(r["time"]) for r in rows]
        off = [float(r["offset"]) for r in rows]
        figures = {"iteration": iteration, "duration": round(t[-1], 3)}
        if radius:
            turned, last = 0.0, None
            for r in rows:
                a = math.atan2(float(r["marker_dy"]), float(r["marker_dx"]))
                if last is not None:
                    turned += math.atan2(math.sin(a - last), math.cos(a - last))
                last = a
            figures["distance"] = round(abs(radius * turned), 2)
            figures["turned"] = round(turned, 3)
            figures["laps"] = round(abs(turned) / (2 * math.pi), 3)
        else:
            figures["distance"] = round(float(rows[-1]["y"]), 2)
        figures["max_offset"] = round(max(abs(o) for o in off), 3)
        figures["mean_offset"] = round(sum(abs(o) for o in off) / len(off), 3)
        if not radius:
            head = []
            for r, o in zip(rows, off):
                phi, theta, psi = float(r["phi"]), float(r["theta"]), float(r["psi"])
                head.append(o + 0.72 * (math.cos(psi) * math.cos(phi) * math.sin(theta)
                                        + math.sin(psi) * math.sin(phi)))
            period = 1 / 0.75
            lean = [float(r["theta"]) for r in rows]
            for name, series in (("head_pp", head), ("body_pp", off), ("lean_pp", lean)):
                cycles = {}
                for ti, v in zip(t, series):
                    if start <= ti < end:
                        cycles.setdefault(int((ti - start) / period), []).append(v)
                full = [c for k, c in cycles.items() if (k + 1) * period + start <= end]
                if full and t[-1] >= end:
                    figures[name] = round(sum(max(c) - min(c) for c in full) / len(full), 3)
                else:
                    figures[name] = "n/a"
            window = [h for ti, h in zip(t, head) if start <= ti < end]
            figures["window_pp"] = (round(max(window) - min(window), 3)
                                    if window and t[-1] >= end else "n/a")
        print(" ".join(f"{k}={v}" for k, v in figures.items()))


if __name__ == "__main__":
    main()
