#!/usr/bin/env python3
"""Random spline problems for comparing two `lath` builds: the same problems solved or refused,
the same curves.

    bench/spline_random.py write PROBLEMS.jsonl [--count 300] [--seed 5]
    bench/spline_random.py compare OLD.jsonl NEW.jsonl

`write`: closed curves (pins near a wavy circle, radius 100, spacing jittered by up to 15%) and
open ones (a random walk of steps 50-120 turning by up to 0.6 rad), 4-12 pins, DES; a fifth with
`tension`, a tenth elastica, a twentieth with one corner. Some have no loop-free spline without
tension, and are refused. `compare`: the results of `lath batch PROBLEMS.jsonl -o OLD.jsonl`
with one build and `-o NEW.jsonl` with another: how many each solved and refused, the largest
difference of `length` and `pin_s` relative to the length and to the error estimate, and the
Newton iterations in all.
"""
import argparse
import json
import math
import random


def write(path, count, seed):
    rng = random.Random(seed)
    lines = []
    for _ in range(count):
        n = rng.randint(4, 12)
        closed = rng.random() < 0.5
        pins = []
        if closed:
            a = [rng.uniform(0, 0.15) for _ in range(3)]
            for k in range(n):
                t = 2 * math.pi * (k + rng.uniform(-0.15, 0.15)) / n
                r = 1 + a[0] * math.cos(2 * t) + a[1] * math.sin(3 * t) + a[2] * math.cos(4 * t)
                pins.append([round(100 * r * math.cos(t), 3), round(100 * r * math.sin(t), 3)])
        else:
            x = y = turn = 0.0
            for _ in range(n):
                pins.append([round(x, 3), round(y, 3)])
                turn += rng.uniform(-0.6, 0.6)
                step = rng.uniform(50, 120)
                x += step * math.cos(turn)
                y += step * math.sin(turn)
        problem = {"pins": pins, "closed": closed, "samples": 5}
        r = rng.random()
        if r < 0.2:
            problem["tension"] = round(rng.uniform(0.1, 5), 3)
        elif r < 0.3:
            problem["energy"] = "elastica"
        elif r < 0.35:
            problem["corners"] = [rng.randrange(n)]
        lines.append(json.dumps(problem))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def compare(old_path, new_path):
    old = [json.loads(line) for line in open(old_path)]
    new = [json.loads(line) for line in open(new_path)]
    counts = {"both solved": 0, "both refused": 0, "only old solved": 0, "only new solved": 0}
    worst = worst_est = 0.0
    iterations = [0, 0]
    for a, b in zip(old, new):
        ea, eb = "error" in a, "error" in b
        if ea and eb:
            counts["both refused"] += 1
        elif ea:
            counts["only new solved"] += 1
        elif eb:
            counts["only old solved"] += 1
        else:
            counts["both solved"] += 1
            iterations[0] += a["iterations"]
            iterations[1] += b["iterations"]
            length = a["length"]
            d = max([abs(a["length"] - b["length"])]
                    + [abs(x - y) for x, y in zip(a["pin_s"], b["pin_s"])]) / length
            worst = max(worst, d)
            est = max(a["error_estimate"], b["error_estimate"])
            worst_est = max(worst_est, d / est)
    print(", ".join(f"{k} {v}" for k, v in counts.items()))
    print(f"largest difference of length and pin_s: {worst:.2e} of the length, "
          f"{worst_est:.2f} of the error estimate")
    print(f"Newton iterations in all (both solved): old {iterations[0]}, new {iterations[1]}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    w = sub.add_parser("write")
    w.add_argument("path")
    w.add_argument("--count", type=int, default=300)
    w.add_argument("--seed", type=int, default=5)
    c = sub.add_parser("compare")
    c.add_argument("old")
    c.add_argument("new")
    args = ap.parse_args()
    if args.cmd == "write":
        write(args.path, args.count, args.seed)
    else:
        compare(args.old, args.new)


if __name__ == "__main__":
    main()
