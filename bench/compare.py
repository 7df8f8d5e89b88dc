"""lath against scipy.integrate.solve_bvp on the same random plane DES problems.

Called by bench/compare.sh, which builds lath and the virtual environment.

1. Generates N seeded random clamped plane DES problems (lath's JSON problem format, one per
   line; see generate()) into OUT/problems.jsonl.
2. Times `lath batch OUT/problems.jsonl` as a whole process (wall clock, median of
   --batch-repeat runs), with the default thread pool and with RAYON_NUM_THREADS=1, and keeps
   its output (the two outputs must be identical).
3. Times `lath::plane::bvp::solve` in-process with the bench_batch example (per problem the median of its
   repeats; the median over the problems).
4. Solves every problem with solve_bvp (analytic Jacobians, a cubic Hermite angle as the
   initial guess, no use of lath's answer) at each --scipy-tol, timing each call in-process,
   one after another.
5. Accuracy: each solver against the reference (the tightest solve_bvp run) and against lath
   (max over the output samples of the position difference), each solver's own end-point
   residual |r(L) - end.point|, and an independent shooting check (each solver's start data
   and loads integrated with DOP853 at rtol 1e-13: |r(L) - end.point|).
6. Prints a markdown table and writes OUT/summary.json and OUT/report.md.
"""

import argparse
import json
import math
import os
import platform
import resource
import statistics
import subprocess
import sys
import time
from multiprocessing import Pool

import numpy as np
import scipy
from scipy.integrate import solve_bvp, solve_ivp

L = 1.0
BETA = 1.0
BRANCH = 1e-3  # position difference above which two solutions are different equilibria


# ------------------------------------------------------------------------------------------
# Problems


def arc_half_turn(d):
    """The half turning theta of a circular arc of length 1 and chord d: sin(theta)/theta = d."""
    lo, hi = 1e-9, math.pi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if math.sin(mid) / mid > d:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def generate(n, seed, tolerance, samples, family="arc"):
    """Seeded random clamped DES problems, start at the origin, chord d in [0.3, 0.8] L in a
    random direction phi.

    family "arc" (moderate data): near the circular arc of length L through the two points,
    turning sign s = +-1 at random: a0 = phi - s theta + U(-0.3, 0.3), a1 = phi + s theta +
    U(-0.3, 0.3), kappa0, kappa1 = s (2 theta / L) U(0.5, 1.5) each, sin(theta)/theta = d/L.

    family "buckled": end angles independent of the chord's arc, a0, a1 = phi + U(-0.8, 0.8),
    kappa0, kappa1 = U(-2, 2) / L: S-shapes and loops under compression P L^4/beta ~ 2e3-6e3
    (beyond the first buckling loads), like the arch R3 of docs/mathematics.md §9.
    """
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        d = rng.uniform(0.3, 0.8) * L
        phi = rng.uniform(-math.pi, math.pi)
        if family == "arc":
            sg = 1.0 if rng.uniform() < 0.5 else -1.0
            th = arc_half_turn(d / L)
            a0 = phi - sg * th + rng.uniform(-0.3, 0.3)
            a1 = phi + sg * th + rng.uniform(-0.3, 0.3)
            k0, k1 = sg * 2 * th / L * rng.uniform(0.5, 1.5, size=2)
        elif family == "buckled":
            a0 = phi + rng.uniform(-0.8, 0.8)
            a1 = phi + rng.uniform(-0.8, 0.8)
            k0, k1 = rng.uniform(-2.0, 2.0, size=2) / L
        else:
            raise ValueError(family)
        out.append(
            {
                "length": L,
                "energy": "des",
                "tolerance": tolerance,
                "samples": samples,
                "start": {"point": [0.0, 0.0], "angle": float(a0), "curvature": float(k0)},
                "end": {
                    "point": [float(d * math.cos(phi)), float(d * math.sin(phi))],
                    "angle": float(a1),
                    "curvature": float(k1),
                },
            }
        )
    return out


def unpack(p):
    s, e = p["start"], p["end"]
    return (
        s["point"][0], s["point"][1], s["angle"], s["curvature"],
        e["point"][0], e["point"][1], e["angle"], e["curvature"],
    )


# ------------------------------------------------------------------------------------------
# solve_bvp: state (x, y, lambda, kappa, kappa'), parameters (M0, Fx, Fy);
# beta kappa'' + M = 0, M = M0 + Fx (y - y0) - Fy (x - x0).


def scipy_solve(p, tol, max_nodes, n_init=21):
    x0, y0, a0, k0, x1, y1, a1, k1 = unpack(p)
    length = p["length"]

    def fun(s, y, q):
        m0, fx, fy = q
        return np.vstack(
            (
                np.cos(y[2]),
                np.sin(y[2]),
                y[3],
                y[4],
                -(m0 + fx * (y[1] - y0) - fy * (y[0] - x0)) / BETA,
            )
        )

    def fun_jac(s, y, q):
        m0, fx, fy = q
        k = s.size
        dy = np.zeros((5, 5, k))
        dy[0, 2] = -np.sin(y[2])
        dy[1, 2] = np.cos(y[2])
        dy[2, 3] = 1.0
        dy[3, 4] = 1.0
        dy[4, 0] = fy / BETA
        dy[4, 1] = -fx / BETA
        dp = np.zeros((5, 3, k))
        dp[4, 0] = -1.0 / BETA
        dp[4, 1] = -(y[1] - y0) / BETA
        dp[4, 2] = (y[0] - x0) / BETA
        return dy, dp

    def bc(ya, yb, q):
        return np.array(
            [ya[0] - x0, ya[1] - y0, ya[2] - a0, ya[3] - k0,
             yb[0] - x1, yb[1] - y1, yb[2] - a1, yb[3] - k1]
        )

    dya = np.zeros((8, 5))
    dyb = np.zeros((8, 5))
    for i in range(4):
        dya[i, i] = 1.0
        dyb[4 + i, i] = 1.0
    dbp = np.zeros((8, 3))

    def bc_jac(ya, yb, q):
        return dya, dyb, dbp

    # Initial guess: the cubic Hermite angle meeting the end angles and curvatures, its
    # position integrated by the trapezoidal rule and corrected linearly onto the end point.
    s = np.linspace(0.0, length, n_init)
    t = s / length
    h00, h10 = 2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t
    h01, h11 = -2 * t**3 + 3 * t**2, t**3 - t**2
    lam = h00 * a0 + h10 * length * k0 + h01 * a1 + h11 * length * k1
    d00, d10 = (6 * t**2 - 6 * t) / length, 3 * t**2 - 4 * t + 1
    d01, d11 = (-6 * t**2 + 6 * t) / length, 3 * t**2 - 2 * t
    kap = d00 * a0 + d10 * k0 + d01 * a1 + d11 * k1
    e00, e10 = (12 * t - 6) / length**2, (6 * t - 4) / length
    e01, e11 = (-12 * t + 6) / length**2, (6 * t - 2) / length
    kp = e00 * a0 + e10 * k0 + e01 * a1 + e11 * k1
    ds = np.diff(s)
    c, sn = np.cos(lam), np.sin(lam)
    x = x0 + np.concatenate(([0.0], np.cumsum(0.5 * ds * (c[1:] + c[:-1]))))
    y = y0 + np.concatenate(([0.0], np.cumsum(0.5 * ds * (sn[1:] + sn[:-1]))))
    x += t * (x1 - x[-1])
    y += t * (y1 - y[-1])
    guess = np.vstack((x, y, lam, kap, kp))
    res = solve_bvp(
        fun, bc, s, guess, p=np.zeros(3), fun_jac=fun_jac, bc_jac=bc_jac,
        tol=tol, max_nodes=max_nodes,
    )
    return res


def scipy_record(p, tol, max_nodes, samples):
    c = time.process_time()
    t = time.perf_counter()
    res = scipy_solve(p, tol, max_nodes)
    dt = time.perf_counter() - t
    dc = time.process_time() - c
    rec = {"time": dt, "cpu": dc, "status": int(res.status), "ok": bool(res.success),
           "nodes": int(res.x.size)}
    if res.success:
        length = p["length"]
        ss = np.linspace(0.0, length, samples)
        ys = res.sol(ss)
        fine = np.linspace(0.0, length, 4001)
        kp = res.sol(fine)[4]
        energy = 0.5 * BETA * simpson(kp**2, length)
        m0, fx, fy = (float(v) for v in res.p)
        x0, y0, a0, k0, x1, y1, a1, k1 = unpack(p)
        end = res.sol(length)
        rec.update(
            points=ys[:2].T.tolist(),
            start=[float(v) for v in res.sol(0.0)],
            moment0=m0, force=[fx, fy], energy=float(energy),
            end_residual=float(math.hypot(end[0] - x1, end[1] - y1)),
        )
    return rec


def simpson(f, length):
    n = f.size - 1
    h = length / n
    return h / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum())


def shoot(p, kp0, m0, force):
    """Integrates the equilibrium from the start data with DOP853: end-point miss."""
    x0, y0, a0, k0, x1, y1, a1, k1 = unpack(p)
    fx, fy = force

    def rhs(s, y):
        return [math.cos(y[2]), math.sin(y[2]), y[3], y[4],
                -(m0 + fx * (y[1] - y0) - fy * (y[0] - x0)) / BETA]

    r = solve_ivp(rhs, (0.0, p["length"]), [x0, y0, a0, k0, kp0], method="DOP853",
                  rtol=1e-13, atol=1e-13)
    if not r.success:
        return float("nan")
    e = r.y[:, -1]
    return float(math.hypot(e[0] - x1, e[1] - y1))


# ------------------------------------------------------------------------------------------
# The shooting check runs on a pool (it is not timed).

_ctx = {}


def _init(ctx):
    _ctx.update(ctx)


def _shoot(job):
    i, kp0, m0, force = job
    return shoot(_ctx["problems"][i], kp0, m0, force)


# ------------------------------------------------------------------------------------------
# Statistics and formatting


def med(v):
    v = [x for x in v if x is not None and not math.isnan(x)]
    return statistics.median(v) if v else float("nan")


def pct(v, q):
    v = sorted(x for x in v if x is not None and not math.isnan(x))
    if not v:
        return float("nan")
    return float(np.percentile(v, q))


def maxd(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return float(np.max(np.hypot(a[:, 0] - b[:, 0], a[:, 1] - b[:, 1])))


def fmt_t(sec):
    if math.isnan(sec):
        return "-"
    if sec >= 1.0:
        return f"{sec:.2f} s"
    if sec >= 1e-3:
        return f"{sec * 1e3:.2f} ms"
    return f"{sec * 1e6:.1f} us"


def fmt_e(x):
    return "-" if x is None or math.isnan(x) else f"{x:.1e}"


def machine():
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {
        "cpu": cpu,
        "nproc": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "platform": platform.platform(),
    }


def load():
    """The 1-minute load average (other processes competing for the 2 cores)."""
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


def run_batch(lath, path, repeat, threads, baseline=None):
    """`lath batch path` repeat times: (walls, cpus, stdout); with `baseline` (another lath
    binary) that one runs before each run of `lath`, alternately under the same load, and its
    (walls, cpus, stdout) come fourth (else None)."""
    env = dict(os.environ)
    if threads is not None:
        env["RAYON_NUM_THREADS"] = str(threads)
    runs = {lath: ([], [], None)}
    if baseline:
        runs[baseline] = ([], [], None)
    for _ in range(repeat):
        for binary in ([baseline] if baseline else []) + [lath]:
            walls, cpus, _ = runs[binary]
            c = resource.getrusage(resource.RUSAGE_CHILDREN)
            t = time.perf_counter()
            r = subprocess.run([binary, "batch", path], env=env, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
            walls.append(time.perf_counter() - t)
            c2 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpus.append(c2.ru_utime - c.ru_utime + c2.ru_stime - c.ru_stime)
            if r.returncode not in (0, 1):
                sys.exit(f"{binary} batch exited with {r.returncode}: {r.stderr}")
            runs[binary] = (walls, cpus, r.stdout)
    return (*runs[lath], runs[baseline] if baseline else None)


# ------------------------------------------------------------------------------------------


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lath", required=True, help="the lath binary (release build)")
    ap.add_argument("--example", required=True, help="the bench_batch example binary")
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("-n", type=int, default=1000, help="number of problems")
    ap.add_argument("--seed", type=int, default=20130119)
    ap.add_argument("--tolerance", type=float, default=1e-10, help="lath's tolerance")
    ap.add_argument("--samples", type=int, default=101, help="output samples per curve")
    ap.add_argument("--family", choices=["arc", "buckled"], default="arc")
    ap.add_argument("--scipy-tol", type=float, nargs="+", default=[1e-6, 1e-8, 1e-10])
    ap.add_argument("--scipy-max-nodes", type=int, default=50000)
    ap.add_argument("--ref-tol", type=float, default=None,
                    help="which solve_bvp run is the reference (default: the tightest)")
    ap.add_argument("--batch-repeat", type=int, default=5)
    ap.add_argument("--inproc-repeat", type=int, default=5)
    ap.add_argument("--workers", type=int, default=2, help="pool for the untimed parts")
    ap.add_argument("--baseline", default=None,
                    help="another lath binary, its `lath batch` run alternately with --lath's")
    a = ap.parse_args()

    os.makedirs(a.out, exist_ok=True)
    info = machine()
    print(f"machine: {info['cpu']}, {info['nproc']} cores; Python {info['python']}, "
          f"numpy {info['numpy']}, scipy {info['scipy']}", flush=True)

    problems = generate(a.n, a.seed, a.tolerance, a.samples, a.family)
    path = os.path.join(a.out, "problems.jsonl")
    with open(path, "w") as f:
        for p in problems:
            f.write(json.dumps(p, separators=(",", ":")) + "\n")
    print(f"wrote {len(problems)} problems to {path} (seed {a.seed})", flush=True)

    loads = {"start": load()}
    # --- lath, whole process
    walls, cpus, out, base = run_batch(a.lath, path, a.batch_repeat, None, a.baseline)
    walls1, cpus1, out1, base1 = run_batch(a.lath, path, a.batch_repeat, 1, a.baseline)
    with open(os.path.join(a.out, "lath_batch.jsonl"), "w") as f:
        f.write(out)
    lath = [json.loads(line) for line in out.splitlines()]
    assert len(lath) == len(problems), "lath batch: one output line per problem"
    assert out1 == out, "lath batch output depends on the thread count"
    loads["after lath batch"] = load()
    print(f"lath batch: {[f'{w:.3f}' for w in walls]} s (default threads), "
          f"{[f'{w:.3f}' for w in walls1]} s (1 thread)", flush=True)
    if base:
        print(f"BASELINE {a.baseline} batch: {[f'{w:.3f}' for w in base[0]]} s (default "
              f"threads), {[f'{w:.3f}' for w in base1[0]]} s (1 thread)", flush=True)

    # --- lath, in-process
    times_path = os.path.join(a.out, "lath_inproc_times.txt")
    r = subprocess.run([a.example, path, "--repeat", str(a.inproc_repeat), "--times", times_path],
                       stdout=subprocess.PIPE, text=True, check=True)
    inproc = json.loads(r.stdout)
    loads["after lath in-process"] = load()
    print(f"lath in-process: median {inproc['median_us']:.1f} us, "
          f"mean {inproc['mean_us']:.1f} us, solved {inproc['solved']}", flush=True)

    # --- solve_bvp, timed in this process, one solve after another
    sp = {}
    for tol in a.scipy_tol:
        recs = []
        t0 = time.perf_counter()
        for p in problems:
            recs.append(scipy_record(p, tol, a.scipy_max_nodes, a.samples))
        sp[tol] = recs
        loads[f"after solve_bvp tol {tol:g}"] = load()
        ok = sum(r["ok"] for r in recs)
        print(f"solve_bvp tol {tol:g}: {time.perf_counter() - t0:.1f} s total, solved {ok}, "
              f"median {fmt_t(med([r['time'] for r in recs]))}", flush=True)

    # --- shooting check (untimed, on a pool)
    ctx = {"problems": problems}
    jobs, keys = [], []
    for i, o in enumerate(lath):
        if "error" not in o:
            keys.append(("lath", i))
            jobs.append((i, o["curvature_rate"][0], o["moment0"], o["force"]))
    for tol, recs in sp.items():
        for i, rr in enumerate(recs):
            if rr["ok"]:
                keys.append((tol, i))
                jobs.append((i, rr["start"][4], rr["moment0"], rr["force"]))
    t0 = time.perf_counter()
    with Pool(a.workers, initializer=_init, initargs=(ctx,)) as pool:
        shots = dict(zip(keys, pool.map(_shoot, jobs, chunksize=16)))
    print(f"shooting check: {time.perf_counter() - t0:.1f} s", flush=True)

    # --- accuracy
    n = len(problems)
    ref_tol = min(sp) if a.ref_tol is None else a.ref_tol
    solvers = {"lath": [None if "error" in o else
                        {"points": o["point"], "moment0": o["moment0"], "force": o["force"],
                         "energy": o["energy"], "end_residual": None}
                        for o in lath]}
    for i, o in enumerate(lath):
        if "error" not in o:
            x1, y1 = problems[i]["end"]["point"]
            e = o["point"][-1]
            solvers["lath"][i]["end_residual"] = math.hypot(e[0] - x1, e[1] - y1)
    for tol, recs in sp.items():
        solvers[f"solve_bvp tol {tol:g}"] = [r if r["ok"] else None for r in recs]
    ref_name = f"solve_bvp tol {ref_tol:g}"

    def compare(x, y):
        """Position differences where both solved and found the same equilibrium; loads; the
        problems where they found different ones, with which one has the lower energy."""
        d, loads, other, lower_x, lower_y = [], [], [], 0, 0
        for i in range(n):
            u, v = solvers[x][i], solvers[y][i]
            if u is None or v is None:
                continue
            diff = maxd(u["points"], v["points"])
            if diff > BRANCH:
                other.append(i + 1)
                eu, ev = u["energy"], v["energy"]
                if eu < ev - 1e-9 * (1 + abs(ev)):
                    lower_x += 1
                elif ev < eu - 1e-9 * (1 + abs(eu)):
                    lower_y += 1
                continue
            d.append(diff)
            scale = 1 + abs(v["moment0"]) + abs(v["force"][0]) + abs(v["force"][1])
            loads.append((abs(u["moment0"] - v["moment0"]) + abs(u["force"][0] - v["force"][0])
                          + abs(u["force"][1] - v["force"][1])) / scale)
        return {"both": len(d) + len(other), "same": len(d), "other": len(other),
                "other_lines": other, "other_lower_first": lower_x,
                "other_lower_second": lower_y, "median": med(d), "p90": pct(d, 90),
                "max": max(d) if d else float("nan"), "loads_median": med(loads),
                "loads_max": max(loads) if loads else float("nan")}

    rows = {}
    for name, sol in solvers.items():
        solved = [i for i in range(n) if sol[i] is not None]
        key = "lath" if name == "lath" else float(name.split()[-1])
        res = [sol[i]["end_residual"] for i in solved]
        sh = [shots[(key, i)] for i in solved]
        rows[name] = {
            "solved": len(solved),
            "vs_ref": compare(name, ref_name) if name != ref_name else None,
            "vs_lath": compare(name, "lath") if name != "lath" else None,
            "end_res_median": med(res), "end_res_max": max(res, default=float("nan")),
            "shoot_median": med(sh), "shoot_p90": pct(sh, 90),
            "shoot_max": max(sh, default=float("nan")),
        }

    # --- timing
    batch_per = statistics.median(walls) / n
    batch1_per = statistics.median(walls1) / n
    lath_inproc = inproc["median_us"] * 1e-6
    sp_med = {tol: med([r["time"] for r in recs]) for tol, recs in sp.items()}
    sp_mean = {tol: statistics.fmean([r["time"] for r in recs]) for tol, recs in sp.items()}
    sp_cpu = {tol: med([r["cpu"] for r in recs]) for tol, recs in sp.items()}
    batch_cpu = statistics.median(cpus) / n
    batch1_cpu = statistics.median(cpus1) / n
    sp_nodes = {tol: med([r["nodes"] for r in recs if r["ok"]]) for tol, recs in sp.items()}
    sp_status = {tol: {str(s): sum(r["status"] == s for r in recs) for s in range(4)}
                 for tol, recs in sp.items()}
    lath_nodes = med([o["nodes"] for o in lath if "error" not in o])
    lath_iters = med([o["iterations"] for o in lath if "error" not in o])
    failures = [(i + 1, o["error"]) for i, o in enumerate(lath) if "error" in o]

    # --- report
    lines = []
    w = lines.append
    w(f"Machine: {info['cpu']}, {info['nproc']} logical CPUs; {info['platform']}")
    w(f"Python {info['python']}, numpy {info['numpy']}, scipy {info['scipy']}")
    w(f"Problems: {n} random clamped plane DES problems, family `{a.family}`, seed {a.seed}; "
      f"lath tolerance {a.tolerance:g}; {a.samples} output samples per curve")
    w("")
    w("| solver | solved | median time per problem | mean | speed-up of lath batch "
      "(default threads) | lath batch (1 thread) | lath in-process | median nodes |")
    w("|---|---|---|---|---|---|---|---|")
    w(f"| `lath batch`, default threads (whole process / {n}) | {rows['lath']['solved']} | "
      f"{fmt_t(batch_per)} | | | | | {lath_nodes:g} |")
    w(f"| `lath batch`, RAYON_NUM_THREADS=1 (whole process / {n}) | {rows['lath']['solved']} "
      f"| {fmt_t(batch1_per)} | | | | | |")
    w(f"| `lath::plane::bvp::solve` in-process (median of per-problem medians) | {inproc['solved']} | "
      f"{fmt_t(lath_inproc)} | {fmt_t(inproc['mean_us'] * 1e-6)} (p90 "
      f"{fmt_t(inproc['p90_us'] * 1e-6)}, max {fmt_t(inproc['max_us'] * 1e-6)}) | | | | "
      f"(median {lath_iters:g} Newton iterations) |")
    for tol in sp:
        name = f"solve_bvp tol {tol:g}"
        w(f"| {name} (in-process, per call) | {rows[name]['solved']} | {fmt_t(sp_med[tol])} | "
          f"{fmt_t(sp_mean[tol])} | {sp_med[tol] / batch_per:.0f}x | "
          f"{sp_med[tol] / batch1_per:.0f}x | {sp_med[tol] / lath_inproc:.0f}x | "
          f"{sp_nodes[tol]:g} |")
    w("")
    w(f"Accuracy: position differences relative to L, max over the {a.samples} samples of "
      f"|r - r_other|, over the problems both solved with the same equilibrium (differences "
      f"> {BRANCH:g} count as another equilibrium); reference = {ref_name} (the tightest "
      "solve_bvp run). Loads: (|dM0| + |dFx| + |dFy|) / (1 + |M0| + |Fx| + |Fy|). Shooting "
      "(independent of both solvers): the solver's start data kappa'(0), M0, F integrated by "
      "DOP853 at rtol = atol = 1e-13, |r(L) - end.point| (includes the amplification of start "
      "errors along the curve).")
    w("")
    w("| solver | vs reference: median | p90 | max | loads median | compared / other equilibrium "
      "| vs lath: median | max | own end residual median / max | shooting median | p90 | max |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, r in rows.items():
        v, l_ = r["vs_ref"], r["vs_lath"]
        ref_cols = ("(is the reference) | | | | | " if v is None else
                    f"{fmt_e(v['median'])} | {fmt_e(v['p90'])} | {fmt_e(v['max'])} | "
                    f"{fmt_e(v['loads_median'])} | {v['same']} / {v['other']} | ")
        lath_cols = ("| | " if l_ is None else f"{fmt_e(l_['median'])} | {fmt_e(l_['max'])} | ")
        w(f"| {name} | {ref_cols}{lath_cols}"
          f"{fmt_e(r['end_res_median'])} / {fmt_e(r['end_res_max'])} | "
          f"{fmt_e(r['shoot_median'])} | {fmt_e(r['shoot_p90'])} | {fmt_e(r['shoot_max'])} |")
    w("")
    for name, r in rows.items():
        l_ = r["vs_lath"]
        if l_ and l_["other"]:
            w(f"- {name} vs lath: {l_['other']} problems with a different equilibrium "
              f"(lower energy: {name} {l_['other_lower_first']}, lath "
              f"{l_['other_lower_second']}); lines {l_['other_lines'][:40]}")
    w("")
    w("solve_bvp status counts (0 ok, 1 max nodes, 2 singular Jacobian, 3 bc_tol not met): " +
      "; ".join(f"tol {t:g}: {s}" for t, s in sp_status.items()) +
      f" (max_nodes {a.scipy_max_nodes})")
    w("")
    w(f"`lath batch` wall clock (s), {a.batch_repeat} runs, default threads: "
      f"{', '.join(f'{x:.4f}' for x in walls)}; RAYON_NUM_THREADS=1: "
      f"{', '.join(f'{x:.4f}' for x in walls1)}")
    w("")
    baseline = None
    if base:
        bper, bper1 = statistics.median(base[0]) / n, statistics.median(base1[0]) / n
        baseline = {"path": a.baseline, "batch_walls_s": base[0], "batch_walls_1thread_s": base1[0],
                    "batch_cpu_s": base[1], "batch_cpu_1thread_s": base1[1],
                    "per_problem_s": bper, "per_problem_1thread_s": bper1,
                    "ratio": bper / batch_per, "ratio_1thread": bper1 / batch1_per,
                    "same_output": base[2] == out}
        w(f"BASELINE `{a.baseline}`, `lath batch` run alternately with this build's (the runs "
          f"above, the same load): median per problem {fmt_t(bper)} default threads, "
          f"{fmt_t(bper1)} 1 thread, against this build's {fmt_t(batch_per)} and "
          f"{fmt_t(batch1_per)}: BASELINE / this build {bper / batch_per:.3f} and "
          f"{bper1 / batch1_per:.3f}; wall clock (s) "
          f"{', '.join(f'{x:.4f}' for x in base[0])}; 1 thread "
          f"{', '.join(f'{x:.4f}' for x in base1[0])}; output "
          f"{'the same' if base[2] == out else 'different'} bytes")
        w("")
    w("CPU time (user + system; less sensitive to competing load than wall clock), per "
      f"problem: `lath batch` default threads {fmt_t(batch_cpu)} (all threads), 1 thread "
      f"{fmt_t(batch1_cpu)}; " + "; ".join(
          f"solve_bvp tol {t:g} median {fmt_t(v)} ({v / batch1_cpu:.0f}x lath batch 1 thread)"
          for t, v in sp_cpu.items()))
    w("")
    w("1-minute load average (2 cores; other processes compete): " +
      ", ".join(f"{k} {v:.2f}" for k, v in loads.items()))
    w("")
    w(f"lath failures: {len(failures)}")
    for line, err in failures:
        w(f"- line {line}: {err}")
        w(f"  `{json.dumps(problems[line - 1], separators=(',', ':'))}`")
    report = "\n".join(lines)
    print()
    print(report)
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write(report + "\n")
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump({"machine": info, "args": vars(a),
                   "lath_batch_per_problem_s": batch_per,
                   "lath_batch_1thread_per_problem_s": batch1_per,
                   "lath_inprocess": inproc, "batch_walls_s": walls,
                   "batch_walls_1thread_s": walls1,
                   "batch_cpu_s": cpus, "batch_cpu_1thread_s": cpus1,
                   "scipy_cpu_median_s": {str(t): v for t, v in sp_cpu.items()},
                   "scipy_median_s": {str(t): v for t, v in sp_med.items()},
                   "scipy_mean_s": {str(t): v for t, v in sp_mean.items()},
                   "scipy_status": {str(t): v for t, v in sp_status.items()},
                   "accuracy": rows, "load_average": loads, "lath_failures": failures,
                   "baseline": baseline}, f, indent=1, default=float)


if __name__ == "__main__":
    main()
