"""lath against scipy.integrate.solve_bvp on the same random plane DES problems.

Called by bench/compare.sh (which builds lath and the virtual environment); see bench/README.md.

1. Generates N seeded random clamped plane DES problems (lath's JSON problem format, one per
   line) into OUT/problems.jsonl.
2. Times `lath batch OUT/problems.jsonl` as a whole process (wall clock, best of nothing: the
   median of --batch-repeat runs), with the default thread pool and with RAYON_NUM_THREADS=1,
   and keeps its output.
3. Times `lath::solve` in-process with the bench_batch example (median of its repeats).
4. Solves every problem with solve_bvp (analytic Jacobians, polynomial initial guess, no use of
   lath's answer) at each --scipy-tol, timing each call in-process, and a subset at
   --ref-tol as the reference.
5. Measures accuracy: against the reference (max over the output samples of the position
   difference), each solver's own end-point residual |r(L) - end.point|, an independent
   shooting check (each solver's start data and loads integrated with DOP853 at rtol 1e-13:
   |r(L) - end.point|), and the lath / solve_bvp disagreement.
6. Prints a markdown table and writes OUT/summary.json and OUT/report.md.
"""

import argparse
import json
import math
import os
import platform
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


def generate(n, seed, tolerance, samples):
    """Random moderate clamped problems: chord 0.3..0.8 L in a random direction phi, end angles
    phi +- 0.8 rad, end curvatures in [-2, 2] / L."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        d = rng.uniform(0.3, 0.8) * L
        phi = rng.uniform(-math.pi, math.pi)
        a0 = phi + rng.uniform(-0.8, 0.8)
        a1 = phi + rng.uniform(-0.8, 0.8)
        k0, k1 = rng.uniform(-2.0, 2.0, size=2) / L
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
    t = time.perf_counter()
    res = scipy_solve(p, tol, max_nodes)
    dt = time.perf_counter() - t
    rec = {"time": dt, "status": int(res.status), "ok": bool(res.success),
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
# Workers for the parts that are not timed (run on a pool).

_ctx = {}


def _init(ctx):
    _ctx.update(ctx)


def _ref(i):
    return i, scipy_record(_ctx["problems"][i], _ctx["ref_tol"], _ctx["ref_nodes"],
                           _ctx["samples"])


def _shoot(job):
    i, kp0, m0, force = job
    return i, shoot(_ctx["problems"][i], kp0, m0, force)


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


def run_batch(lath, path, repeat, threads):
    env = dict(os.environ)
    if threads is not None:
        env["RAYON_NUM_THREADS"] = str(threads)
    walls = []
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        r = subprocess.run([lath, "batch", path], env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
        walls.append(time.perf_counter() - t)
        if r.returncode not in (0, 1):
            sys.exit(f"lath batch exited with {r.returncode}: {r.stderr}")
        out = r.stdout
    return walls, out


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
    ap.add_argument("--scipy-tol", type=float, nargs="+", default=[1e-8, 1e-10])
    ap.add_argument("--scipy-max-nodes", type=int, default=100000)
    ap.add_argument("--ref-tol", type=float, default=1e-12)
    ap.add_argument("--ref-nodes", type=int, default=300000)
    ap.add_argument("--ref-subset", type=int, default=100,
                    help="reference solves on the first K problems")
    ap.add_argument("--batch-repeat", type=int, default=5)
    ap.add_argument("--inproc-repeat", type=int, default=5)
    ap.add_argument("--workers", type=int, default=2, help="pool for the untimed parts")
    a = ap.parse_args()

    os.makedirs(a.out, exist_ok=True)
    info = machine()
    print(f"machine: {info['cpu']}, {info['nproc']} cores; Python {info['python']}, "
          f"numpy {info['numpy']}, scipy {info['scipy']}", flush=True)

    problems = generate(a.n, a.seed, a.tolerance, a.samples)
    path = os.path.join(a.out, "problems.jsonl")
    with open(path, "w") as f:
        for p in problems:
            f.write(json.dumps(p, separators=(",", ":")) + "\n")
    print(f"wrote {len(problems)} problems to {path} (seed {a.seed})", flush=True)

    # --- lath, whole process
    walls, out = run_batch(a.lath, path, a.batch_repeat, None)
    walls1, out1 = run_batch(a.lath, path, a.batch_repeat, 1)
    with open(os.path.join(a.out, "lath_batch.jsonl"), "w") as f:
        f.write(out)
    lath = [json.loads(line) for line in out.splitlines()]
    assert len(lath) == len(problems), "lath batch: one output line per problem"
    assert out1 == out, "lath batch output depends on the thread count"
    print(f"lath batch: {[f'{w:.3f}' for w in walls]} s (default threads), "
          f"{[f'{w:.3f}' for w in walls1]} s (1 thread)", flush=True)

    # --- lath, in-process
    times_path = os.path.join(a.out, "lath_inproc_times.txt")
    r = subprocess.run([a.example, path, "--repeat", str(a.inproc_repeat), "--times", times_path],
                       stdout=subprocess.PIPE, text=True, check=True)
    inproc = json.loads(r.stdout)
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
        ok = sum(r["ok"] for r in recs)
        print(f"solve_bvp tol {tol:g}: {time.perf_counter() - t0:.1f} s total, solved {ok}, "
              f"median {fmt_t(med([r['time'] for r in recs]))}", flush=True)

    # --- reference (untimed, on a pool)
    k = min(a.ref_subset, len(problems))
    ctx = {"problems": problems, "ref_tol": a.ref_tol, "ref_nodes": a.ref_nodes,
           "samples": a.samples}
    t0 = time.perf_counter()
    with Pool(a.workers, initializer=_init, initargs=(ctx,)) as pool:
        ref = dict(pool.map(_ref, range(k)))
        print(f"reference solve_bvp tol {a.ref_tol:g} on {k}: "
              f"{time.perf_counter() - t0:.1f} s, solved {sum(r['ok'] for r in ref.values())}",
              flush=True)
        # --- shooting check (untimed)
        jobs = []
        for i, o in enumerate(lath):
            if "error" not in o:
                jobs.append((("lath", i), o["curvature_rate"][0], o["moment0"], o["force"]))
        for tol, recs in sp.items():
            for i, rr in enumerate(recs):
                if rr["ok"]:
                    jobs.append(((tol, i), rr["start"][4], rr["moment0"], rr["force"]))
        keys = [j[0] for j in jobs]
        shot = pool.map(_shoot, [(key[1], kp, m0, f) for key, kp, m0, f in jobs], chunksize=16)
        shots = {key: v for key, (_, v) in zip(keys, shot)}

    # --- accuracy
    def lath_ok(i):
        return "error" not in lath[i]

    rows = {}

    def stats(name, ok, points, energy, end_res, shoot_of, loads):
        ref_err, ref_load, other_branch = [], [], 0
        for i in range(k):
            if not (ok(i) and ref[i]["ok"]):
                continue
            d = maxd(points(i), ref[i]["points"])
            if d > BRANCH:
                other_branch += 1
                continue
            ref_err.append(d)
            m0, f = loads(i)
            rm, rf = ref[i]["moment0"], ref[i]["force"]
            scale = 1 + abs(rm) + abs(rf[0]) + abs(rf[1])
            ref_load.append((abs(m0 - rm) + abs(f[0] - rf[0]) + abs(f[1] - rf[1])) / scale)
        solved = [i for i in range(len(problems)) if ok(i)]
        rows[name] = {
            "solved": len(solved),
            "ref_compared": len(ref_err),
            "ref_other_branch": other_branch,
            "ref_err_median": med(ref_err),
            "ref_err_max": max(ref_err) if ref_err else float("nan"),
            "ref_load_median": med(ref_load),
            "end_res_median": med([end_res(i) for i in solved]),
            "end_res_max": max((end_res(i) for i in solved), default=float("nan")),
            "shoot_median": med([shoot_of(i) for i in solved]),
            "shoot_p90": pct([shoot_of(i) for i in solved], 90),
        }

    def lath_end_res(i):
        x1, y1 = problems[i]["end"]["point"]
        e = lath[i]["point"][-1]
        return math.hypot(e[0] - x1, e[1] - y1)

    stats("lath", lath_ok, lambda i: lath[i]["point"], None, lath_end_res,
          lambda i: shots[("lath", i)], lambda i: (lath[i]["moment0"], lath[i]["force"]))
    for tol, recs in sp.items():
        stats(f"solve_bvp tol {tol:g}", lambda i, r=recs: r[i]["ok"],
              lambda i, r=recs: r[i]["points"], None, lambda i, r=recs: r[i]["end_residual"],
              lambda i, t=tol: shots[(t, i)],
              lambda i, r=recs: (r[i]["moment0"], r[i]["force"]))
    ref_ok = sum(r["ok"] for r in ref.values())

    # disagreement lath vs each scipy run, and branches
    agree = {}
    for tol, recs in sp.items():
        d, lower_lath, lower_sp, both = [], 0, 0, 0
        mism = []
        for i in range(len(problems)):
            if not (lath_ok(i) and recs[i]["ok"]):
                continue
            both += 1
            x = maxd(lath[i]["point"], recs[i]["points"])
            if x > BRANCH:
                el, es = lath[i]["energy"], recs[i]["energy"]
                if el < es - 1e-9 * (1 + abs(es)):
                    lower_lath += 1
                elif es < el - 1e-9 * (1 + abs(el)):
                    lower_sp += 1
                mism.append(i + 1)
                continue
            d.append(x)
        agree[tol] = {
            "both_solved": both, "same_branch": len(d), "other_branch": both - len(d),
            "other_branch_lath_lower_energy": lower_lath,
            "other_branch_scipy_lower_energy": lower_sp,
            "other_branch_lines": mism[:50],
            "diff_median": med(d), "diff_p90": pct(d, 90),
            "diff_max": max(d) if d else float("nan"),
        }

    # --- timing
    n = len(problems)
    batch_per = statistics.median(walls) / n
    batch1_per = statistics.median(walls1) / n
    lath_inproc = inproc["median_us"] * 1e-6
    timing = {
        "lath batch (default threads, whole process / N)": batch_per,
        "lath batch (RAYON_NUM_THREADS=1, whole process / N)": batch1_per,
        "lath::solve in-process (median)": lath_inproc,
    }
    sp_med = {tol: med([r["time"] for r in recs]) for tol, recs in sp.items()}
    sp_nodes = {tol: med([r["nodes"] for r in recs if r["ok"]]) for tol, recs in sp.items()}
    sp_status = {tol: {str(s): sum(r["status"] == s for r in recs) for s in range(4)}
                 for tol, recs in sp.items()}
    lath_nodes = med([o["nodes"] for o in lath if "error" not in o])
    failures = [(i + 1, o["error"]) for i, o in enumerate(lath) if "error" in o]

    # --- report
    lines = []
    w = lines.append
    w(f"Machine: {info['cpu']}, {info['nproc']} logical CPUs; {info['platform']}")
    w(f"Python {info['python']}, numpy {info['numpy']}, scipy {info['scipy']}")
    w(f"Problems: {n} random clamped plane DES problems (seed {a.seed}), lath tolerance "
      f"{a.tolerance:g}, {a.samples} output samples; reference solve_bvp tol {a.ref_tol:g} on "
      f"the first {k} ({ref_ok} solved)")
    w("")
    w("| solver | solved | median time per problem | lath speed-up (batch, default threads) "
      "| (batch, 1 thread) | (in-process) | median nodes |")
    w("|---|---|---|---|---|---|---|")
    w(f"| lath batch, default threads (whole process / {n}) | {rows['lath']['solved']} | "
      f"{fmt_t(batch_per)} | | | | {lath_nodes:g} |")
    w(f"| lath batch, RAYON_NUM_THREADS=1 (whole process / {n}) | {rows['lath']['solved']} | "
      f"{fmt_t(batch1_per)} | | | | |")
    w(f"| lath::solve in-process (median of per-problem medians) | {inproc['solved']} | "
      f"{fmt_t(lath_inproc)} (mean {fmt_t(inproc['mean_us'] * 1e-6)}, p90 "
      f"{fmt_t(inproc['p90_us'] * 1e-6)}, max {fmt_t(inproc['max_us'] * 1e-6)}) | | | | |")
    for tol in sp:
        name = f"solve_bvp tol {tol:g}"
        w(f"| {name} (in-process, per call) | {rows[name]['solved']} | {fmt_t(sp_med[tol])} | "
          f"{sp_med[tol] / batch_per:.0f}x | {sp_med[tol] / batch1_per:.0f}x | "
          f"{sp_med[tol] / lath_inproc:.0f}x | {sp_nodes[tol]:g} |")
    w("")
    w(f"Accuracy (positions relative to L; 'vs reference' on the first {k} problems, same "
      f"equilibrium only, max over the {a.samples} samples of |r - r_ref|; 'shooting': the "
      "solver's start data and loads integrated by DOP853 at rtol 1e-13, |r(L) - end.point|):")
    w("")
    w("| solver | vs reference: median | max | compared | other equilibrium | loads vs ref "
      "(median, relative) | own end residual: median | max | shooting: median | p90 |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for name, r in rows.items():
        w(f"| {name} | {fmt_e(r['ref_err_median'])} | {fmt_e(r['ref_err_max'])} | "
          f"{r['ref_compared']} | {r['ref_other_branch']} | {fmt_e(r['ref_load_median'])} | "
          f"{fmt_e(r['end_res_median'])} | {fmt_e(r['end_res_max'])} | "
          f"{fmt_e(r['shoot_median'])} | {fmt_e(r['shoot_p90'])} |")
    w("")
    w("Disagreement lath vs solve_bvp (max over samples of |r_lath - r_scipy|, problems both "
      "solved):")
    w("")
    w("| solve_bvp tol | both solved | same equilibrium | median | p90 | max | other "
      "equilibrium (lath lower energy / scipy lower) |")
    w("|---|---|---|---|---|---|---|")
    for tol, g in agree.items():
        w(f"| {tol:g} | {g['both_solved']} | {g['same_branch']} | {fmt_e(g['diff_median'])} | "
          f"{fmt_e(g['diff_p90'])} | {fmt_e(g['diff_max'])} | {g['other_branch']} "
          f"({g['other_branch_lath_lower_energy']} / {g['other_branch_scipy_lower_energy']}) |")
    w("")
    w("solve_bvp status counts (0 ok, 1 max nodes, 2 singular, 3 bc_tol): " +
      "; ".join(f"tol {t:g}: {s}" for t, s in sp_status.items()))
    w(f"lath batch wall clock (s), default threads: {', '.join(f'{x:.4f}' for x in walls)}; "
      f"1 thread: {', '.join(f'{x:.4f}' for x in walls1)}")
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
        json.dump({"machine": info, "args": vars(a), "timing_s": timing,
                   "scipy_median_s": {str(t): v for t, v in sp_med.items()},
                   "scipy_status": {str(t): v for t, v in sp_status.items()},
                   "lath_inprocess": inproc, "batch_walls_s": walls,
                   "batch_walls_1thread_s": walls1, "accuracy": rows,
                   "agreement": {str(t): v for t, v in agree.items()},
                   "lath_failures": failures}, f, indent=1, default=float)


if __name__ == "__main__":
    main()
