"""lath's 3D solvers against scipy.integrate.solve_bvp on the same clamped 3D DES problems.

Called by `bench/compare.sh --space`, which builds lath and the virtual environment.

1. Generates N seeded random clamped 3D DES problems (L = beta = 1, no torque; see generate())
   plus R5 (helix) and R6 (torque) of docs/mathematics.md §9, as lath JSON lines, into
   OUT/problems.jsonl.
2. Times lath in-process with the bench_space example: finite elements (`lath::space::fem::solve`) at
   each --fem configuration (DEGREE:ELEMENTS), the bare solve and with the error estimate, and
   the spectral solver (`lath::space::bvp`) at each --spectral tolerance.
3. Times `lath batch` (whole process) on the same problems for each --batch configuration
   (the spectral solver, the default, and `solver = fem`).
4. Solves every problem with solve_bvp on the natural-frame equilibrium ODE (see scipy_solve())
   at each --scipy-tol, timing each call in-process, one after another.
5. Accuracy against the reference (--reference, a lath configuration, by default the spectral
   solver at tol 1e-12) and against the tightest solve_bvp run (an independent method): max
   over 101 arc-length samples of |r - r_ref| / L; and an independent shooting check of
   solve_bvp's start data (DOP853 at rtol 1e-13 from its r, frame, k, k', M at s = 0 and F).
6. Prints a markdown report and writes OUT/report.md and OUT/summary.json.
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

import numpy as np
import scipy
from scipy.integrate import solve_bvp, solve_ivp

BETA = 1.0
BRANCH = 1e-3  # position difference (relative to L) above which two solutions differ


# ------------------------------------------------------------------------------------------
# Natural-frame kinematics: state r, T, M1, M2 with r' = T, T' = k1 M1 + k2 M2,
# M1' = -k1 T, M2' = -k2 T (docs/mathematics.md §3).


def gauge(t):
    """M1(0): z x T normalised (x x T when T is nearly along z), as lath::space::fem's curve."""
    a = np.array([0.0, 0.0, 1.0]) if abs(t[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    m = np.cross(a, t)
    return m / np.linalg.norm(m)


def perp(t):
    """Two unit vectors perpendicular to the unit vector t."""
    a = gauge(t)
    return a, np.cross(t, a)


def frame_curve(k, length, t0=(1.0, 0.0, 0.0), m10=(0.0, 1.0, 0.0)):
    """Integrates the frame for the natural curvature k(s) -> (k1, k2) from the origin
    (DOP853, rtol = atol = 1e-13); returns the dense solution of (r, T, M1, M2)."""
    t0, m10 = np.array(t0, float), np.array(m10, float)

    def rhs(s, y):
        k1, k2 = k(s)
        t, m1, m2 = y[3:6], y[6:9], y[9:12]
        return np.concatenate((t, k1 * m1 + k2 * m2, -k1 * t, -k2 * t))

    y0 = np.concatenate((np.zeros(3), t0, m10, np.cross(t0, m10)))
    r = solve_ivp(rhs, (0.0, length), y0, method="DOP853", rtol=1e-13, atol=1e-13,
                  dense_output=True)
    assert r.success
    return r.sol


def end_data(sol, k, s):
    y = sol(s)
    k1, k2 = k(s)
    return {"point": y[0:3].tolist(), "tangent": y[3:6].tolist(),
            "curvature": (k1 * y[6:9] + k2 * y[9:12]).tolist()}


def problem_line(length, start, end, torque, samples, name):
    p = {"length": length, "energy": "des", "samples": samples, "start": start, "end": end}
    if torque != 0.0:
        p["load"] = {"torque": torque}
    return p, name


def generate(n, seed, samples):
    """Seeded random clamped 3D DES problems, L = beta = 1, no torque, clamped in position,
    tangent and curvature vector at both ends, with the end data of a generating curve that
    starts at the origin along x (M1 = y, M2 = z), alternately:

    - "quad": natural curvature k_i(s) = a_i + b_i s + c_i s^2, a_i, b_i ~ U(-2, 2),
      c_i ~ U(-1, 1) (the R6 type, linear k, is an equilibrium under a torque; the quadratic
      term and the missing torque move the answer off the generating curve);
    - "helix": a perturbed helix, k = (kappa + d s)(cos th, sin th), th = phi + tau s + e s^2,
      kappa ~ U(1, 3), tau ~ U(0.3, 1.5), d ~ U(-0.5, 0.5), e ~ U(-0.5, 0.5), phi ~ U(-pi, pi).

    The DES minimiser between those end data is near (not equal to) the generating curve.
    """
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        if i % 2 == 0:
            a, b = rng.uniform(-2, 2, 2), rng.uniform(-2, 2, 2)
            c = rng.uniform(-1, 1, 2)

            def k(s, a=a, b=b, c=c):
                return a + b * s + c * s * s
            kind = "quad"
        else:
            kap, tau = rng.uniform(1, 3), rng.uniform(0.3, 1.5)
            d, e, phi = rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-math.pi,
                                                                                    math.pi)

            def k(s, kap=kap, tau=tau, d=d, e=e, phi=phi):
                th = phi + tau * s + e * s * s
                return (kap + d * s) * np.array([math.cos(th), math.sin(th)])
            kind = "helix"
        sol = frame_curve(k, 1.0)
        out.append(problem_line(1.0, end_data(sol, k, 0.0), end_data(sol, k, 1.0), 0.0,
                                samples, f"{kind} {i + 1}"))
    # R5: the helix kappa = 2, tau = 0.7, L = 3 (docs/mathematics.md §9), clamped to its own data
    kap, tau, length = 2.0, 0.7, 3.0
    w = math.hypot(kap, tau)
    rad, h = kap / w**2, tau / w**2

    def helix(s):
        c, sn = math.cos(w * s), math.sin(w * s)
        return {"point": [rad * c, rad * sn, h * w * s],
                "tangent": [-rad * w * sn, rad * w * c, h * w],
                "curvature": [-kap * c, -kap * sn, 0.0]}
    out.append(problem_line(length, helix(0.0), helix(length), 0.0, samples, "R5 helix"))
    # R6: k1 = 0.5 + 1.5 s, k2 = -0.3 + 0.8 s, L = 2, torque -0.85 (the curve itself)

    def k6(s):
        return np.array([0.5 + 1.5 * s, -0.3 + 0.8 * s])
    sol = frame_curve(k6, 2.0)
    out.append(problem_line(2.0, end_data(sol, k6, 0.0), end_data(sol, k6, 2.0), -0.85,
                            samples, "R6 torque"))
    return out


# ------------------------------------------------------------------------------------------
# solve_bvp on the natural-frame equilibrium (docs/mathematics.md §3-4):
# state y (19): r (0-2), T (3-5), M1 (6-8), M2 (9-11), k (12-13), k' (14-15), M (16-18);
# unknown parameters F (3).
#   r' = T, T' = k1 M1 + k2 M2, M1' = -k1 T, M2' = -k2 T, k' = k', beta k1'' = -M.M2,
#   beta k2'' = M.M1, M' = -T x F.
# Boundary conditions (22): at s = 0, r, T, M1 (the gauge: z x T0 normalised), M2 = T0 x M1,
# k = (K0.M1, K0.M2) and the torque M.T - beta (k1 k2' - k2 k1') = mu (15); at s = L, r and
# the two components of T and K = k1 M1 + k2 M2 perpendicular to the end tangent (7).


def skew(v):
    """The matrix of v x (.) for an array v of shape (3, m): shape (3, 3, m)."""
    z = np.zeros_like(v[0])
    return np.array([[z, -v[2], v[1]], [v[2], z, -v[0]], [-v[1], v[0], z]])


def unpack(p):
    s, e = p["start"], p["end"]
    return [np.array(s[k], float) for k in ("point", "tangent", "curvature")] + \
        [np.array(e[k], float) for k in ("point", "tangent", "curvature")]


def scipy_solve(p, tol, max_nodes, n_init=21):
    r0, t0, c0, r1, t1, c1 = unpack(p)
    length = p["length"]
    mu = p.get("load", {}).get("torque", 0.0)
    a0 = gauge(t0)
    b0 = np.cross(t0, a0)
    e1, e2 = perp(t1)

    def fun(s, y, f):
        t, m1, m2, k, kp, m = y[3:6], y[6:9], y[9:12], y[12:14], y[14:16], y[16:19]
        return np.vstack((
            t,
            k[0] * m1 + k[1] * m2,
            -k[0] * t,
            -k[1] * t,
            kp,
            -np.einsum("im,im->m", m, m2) / BETA,
            np.einsum("im,im->m", m, m1) / BETA,
            np.cross(f, t, axis=0),
        ))

    eye = np.eye(3)

    def fun_jac(s, y, f):
        n = s.size
        t, m1, m2, k, m = y[3:6], y[6:9], y[9:12], y[12:14], y[16:19]
        dy = np.zeros((19, 19, n))
        dy[0:3, 3:6] = eye[:, :, None]
        dy[3:6, 6:9] = eye[:, :, None] * k[0]
        dy[3:6, 9:12] = eye[:, :, None] * k[1]
        dy[3:6, 12] = m1
        dy[3:6, 13] = m2
        dy[6:9, 3:6] = -eye[:, :, None] * k[0]
        dy[6:9, 12] = -t
        dy[9:12, 3:6] = -eye[:, :, None] * k[1]
        dy[9:12, 13] = -t
        dy[12, 14] = 1.0
        dy[13, 15] = 1.0
        dy[14, 16:19] = -m2 / BETA
        dy[14, 9:12] = -m / BETA
        dy[15, 16:19] = m1 / BETA
        dy[15, 6:9] = m / BETA
        fm = np.broadcast_to(f[:, None], (3, n))
        dy[16:19, 3:6] = skew(fm)  # d(F x T)/dT
        df = np.zeros((19, 3, n))
        df[16:19, :] = -skew(t)  # d(F x T)/dF = -[T]x
        return dy, df

    def bc(ya, yb, f):
        ka = np.array([c0 @ a0, c0 @ b0])
        ta, kpa, ma = ya[3:6], ya[14:16], ya[16:19]
        kb = yb[12] * yb[6:9] + yb[13] * yb[9:12]
        return np.concatenate((
            ya[0:3] - r0, ta - t0, ya[6:9] - a0, ya[9:12] - b0, ya[12:14] - ka,
            [ma @ ta - BETA * (ya[12] * kpa[1] - ya[13] * kpa[0]) - mu],
            yb[0:3] - r1,
            [(yb[3:6] - t1) @ e1, (yb[3:6] - t1) @ e2],
            [(kb - c1) @ e1, (kb - c1) @ e2],
        ))

    def bc_jac(ya, yb, f):
        ja = np.zeros((22, 19))
        jb = np.zeros((22, 19))
        ja[0:14, 0:14] = np.eye(14)
        # torque row: d/dT = M, d/dM = T, d/dk1 = -beta k2', d/dk2 = beta k1',
        # d/dk1' = beta k2, d/dk2' = -beta k1
        ja[14, 3:6] = ya[16:19]
        ja[14, 16:19] = ya[3:6]
        ja[14, 12] = -BETA * ya[15]
        ja[14, 13] = BETA * ya[14]
        ja[14, 14] = BETA * ya[13]
        ja[14, 15] = -BETA * ya[12]
        jb[15:18, 0:3] = np.eye(3)
        jb[18, 3:6] = e1
        jb[19, 3:6] = e2
        for row, e in ((20, e1), (21, e2)):
            jb[row, 6:9] = yb[12] * e
            jb[row, 9:12] = yb[13] * e
            jb[row, 12] = yb[6:9] @ e
            jb[row, 13] = yb[9:12] @ e
        return ja, jb, np.zeros((22, 3))

    # Initial guess from the end data alone: the quintic Hermite curve q(t), t = s/L, with
    # q, q' = L T, q'' = L^2 K at both ends; T = q'/|q'|, the frame transported by projection
    # from the gauge, k = (T'.M1, T'.M2) and k' by finite differences, M = 0, F = 0.
    s = np.linspace(0.0, length, n_init)
    t = s / length
    h = [1 - 10 * t**3 + 15 * t**4 - 6 * t**5, t - 6 * t**3 + 8 * t**4 - 3 * t**5,
         0.5 * (t**2 - 3 * t**3 + 3 * t**4 - t**5), 10 * t**3 - 15 * t**4 + 6 * t**5,
         -4 * t**3 + 7 * t**4 - 3 * t**5, 0.5 * (t**3 - 2 * t**4 + t**5)]
    coef = [r0, length * t0, length**2 * c0, r1, length * t1, length**2 * c1]
    q = sum(np.outer(c, hh) for c, hh in zip(coef, h))
    dq = np.gradient(q, s, axis=1, edge_order=2)
    tg = dq / np.linalg.norm(dq, axis=0)
    tg[:, 0], tg[:, -1] = t0, t1
    m1 = np.zeros((3, n_init))
    m1[:, 0] = a0
    for i in range(1, n_init):
        v = m1[:, i - 1] - (m1[:, i - 1] @ tg[:, i]) * tg[:, i]
        m1[:, i] = v / np.linalg.norm(v)
    m2 = np.cross(tg, m1, axis=0)
    dt = np.gradient(tg, s, axis=1, edge_order=2)
    k = np.vstack((np.einsum("im,im->m", dt, m1), np.einsum("im,im->m", dt, m2)))
    kp = np.gradient(k, s, axis=1, edge_order=2)
    guess = np.vstack((q, tg, m1, m2, k, kp, np.zeros((3, n_init))))
    return solve_bvp(fun, bc, s, guess, p=np.zeros(3), fun_jac=fun_jac, bc_jac=bc_jac,
                     tol=tol, max_nodes=max_nodes)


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
        r1 = np.array(p["end"]["point"])
        rec.update(points=ys[0:3].T.tolist(), start=res.sol(0.0).tolist(),
                   force=res.p.tolist(),
                   end_residual=float(np.linalg.norm(res.sol(length)[0:3] - r1)))
    return rec


def shoot(p, y0, force):
    """Integrates the equilibrium ODE from the solver's start state and force (DOP853, rtol =
    atol = 1e-13): the end-point miss |r(L) - end.point| / L."""
    f = np.array(force)

    def rhs(s, y):
        t, m1, m2, k, kp, m = y[3:6], y[6:9], y[9:12], y[12:14], y[14:16], y[16:19]
        return np.concatenate((t, k[0] * m1 + k[1] * m2, -k[0] * t, -k[1] * t, kp,
                               [-(m @ m2) / BETA, (m @ m1) / BETA], np.cross(f, t)))

    r = solve_ivp(rhs, (0.0, p["length"]), np.array(y0), method="DOP853", rtol=1e-13,
                  atol=1e-13)
    if not r.success:
        return float("nan")
    return float(np.linalg.norm(r.y[0:3, -1] - np.array(p["end"]["point"]))) / p["length"]


# ------------------------------------------------------------------------------------------


def med(v):
    v = [x for x in v if x is not None and not math.isnan(x)]
    return statistics.median(v) if v else float("nan")


def fmt_t(sec):
    if sec is None or math.isnan(sec):
        return "-"
    if sec >= 1.0:
        return f"{sec:.2f} s"
    if sec >= 1e-3:
        return f"{sec * 1e3:.2f} ms"
    return f"{sec * 1e6:.1f} us"


def fmt_e(x):
    return "-" if x is None or math.isnan(x) else f"{x:.1e}"


def load():
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


def maxd(a, b, length):
    a, b = np.asarray(a), np.asarray(b)
    return float(np.max(np.linalg.norm(a - b, axis=1))) / length


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lath", required=True, help="the lath binary (release build)")
    ap.add_argument("--example", required=True, help="the bench_space example binary")
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("-n", type=int, default=40, help="number of random problems")
    ap.add_argument("--seed", type=int, default=20130119)
    ap.add_argument("--samples", type=int, default=101)
    ap.add_argument("--fem", default="3:64,5:8,5:16,5:24,5:32,5:64",
                    help="finite element configurations DEGREE:ELEMENTS for bench_space")
    ap.add_argument("--spectral", default="1e-10,1e-12",
                    help="tolerances of the spectral solver lath::space::bvp for bench_space")
    ap.add_argument("--reference", default="spectral:1e-12",
                    help="the lath configuration used as the reference curve (the tightest "
                         "solve_bvp run is the second reference)")
    ap.add_argument("--batch", default="fem:5:32,spectral",
                    help="`lath batch` configurations: fem:DEGREE:ELEMENTS or spectral")
    ap.add_argument("--scipy-tol", type=float, nargs="+", default=[1e-6, 1e-8, 1e-10])
    ap.add_argument("--scipy-max-nodes", type=int, default=20000)
    ap.add_argument("--batch-repeat", type=int, default=3)
    ap.add_argument("--inproc-repeat", type=int, default=5)
    ap.add_argument("--baseline", default=None,
                    help="another lath binary, its `lath batch` run alternately with --lath's")
    a = ap.parse_args()

    os.makedirs(a.out, exist_ok=True)
    info = {"cpu": "?", "nproc": os.cpu_count(), "python": platform.python_version(),
            "numpy": np.__version__, "scipy": scipy.__version__,
            "platform": platform.platform()}
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                info["cpu"] = line.split(":", 1)[1].strip()
                break
    print(f"machine: {info['cpu']}, {info['nproc']} cores; Python {info['python']}, numpy "
          f"{info['numpy']}, scipy {info['scipy']}", flush=True)

    gen = generate(a.n, a.seed, a.samples)
    problems = [p for p, _ in gen]
    names = [nm for _, nm in gen]
    path = os.path.join(a.out, "problems.jsonl")
    with open(path, "w") as f:
        for p in problems:
            f.write(json.dumps(p, separators=(",", ":")) + "\n")
    print(f"wrote {len(problems)} problems to {path} (seed {a.seed})", flush=True)
    loads = {"start": load()}

    # --- lath in-process
    res_path = os.path.join(a.out, "lath_inproc.jsonl")
    fem_cfg = [c for c in a.fem.split(",") if c]
    spec_cfg = [c for c in a.spectral.split(",") if c]
    kind, _, val = a.reference.partition(":")
    if kind == "fem" and val not in fem_cfg:
        fem_cfg.append(val)
    if kind == "spectral" and val not in spec_cfg:
        spec_cfg.append(val)
    fem_cfg.sort(key=lambda c: [int(x) for x in c.split(":")])
    cmd = [a.example, path, "--repeat", str(a.inproc_repeat), "--samples", str(a.samples),
           "--out", res_path]
    if fem_cfg:
        cmd += ["--fem", ",".join(fem_cfg)]
    if spec_cfg:
        cmd += ["--spectral", ",".join(spec_cfg)]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, text=True, check=True)
    summaries = [json.loads(line) for line in r.stdout.splitlines()]
    methods = [x["method"] for x in summaries]
    loads["after lath in-process"] = load()
    lath = {}
    with open(res_path) as f:
        for line in f:
            o = json.loads(line)
            lath.setdefault(o["method"], {})[o["line"] - 1] = o
    for s in summaries:
        print(f"lath {s['method']}: solved {s['solved']}, median {s['median_us']:.1f} us "
              f"(with estimate {s['median_with_estimate_us']:.1f} us)", flush=True)

    # --- lath batch, whole process: each --batch configuration
    batches = []
    for cfg in a.batch.split(","):
        if cfg == "spectral":
            solver = None
            label = "spectral (default solver, tolerance 1e-10)"
        else:
            deg, el = (int(x) for x in cfg.split(":")[1:])
            solver = {"method": "fem", "degree": deg, "elements": el}
            label = f"fem degree {deg}, {el} spans, with the estimate"
        bpath = os.path.join(a.out, f"problems_batch_{cfg.replace(':', '_')}.jsonl")
        with open(bpath, "w") as f:
            for p in problems:
                q = dict(p, solver=solver) if solver else p
                f.write(json.dumps(q, separators=(",", ":")) + "\n")
        # (with --baseline, that binary's run before each of --lath's, under the same load)
        runs = {b: ([], [], None) for b in ([a.baseline] if a.baseline else []) + [a.lath]}
        for _ in range(a.batch_repeat):
            for binary, (walls, cpus, _) in list(runs.items()):
                c = resource.getrusage(resource.RUSAGE_CHILDREN)
                t = time.perf_counter()
                br = subprocess.run([binary, "batch", bpath], stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True)
                walls.append(time.perf_counter() - t)
                c2 = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpus.append(c2.ru_utime - c.ru_utime + c2.ru_stime - c.ru_stime)
                if br.returncode not in (0, 1):
                    sys.exit(f"{binary} batch exited with {br.returncode}: {br.stderr}")
                runs[binary] = (walls, cpus, br.stdout)
        walls, cpus, bout = runs[a.lath]
        blines = [json.loads(x) for x in bout.splitlines()]
        ok = sum("error" not in o for o in blines)
        loads[f"after lath batch {cfg}"] = load()
        print(f"lath batch ({cfg}): {[f'{w:.3f}' for w in walls]} s, solved {ok}", flush=True)
        batch = {"cfg": cfg, "label": label, "walls": walls, "cpus": cpus, "ok": ok,
                 "per": statistics.median(walls) / len(problems),
                 "cpu_per": statistics.median(cpus) / len(problems)}
        if a.baseline:
            bwalls, bcpus, bbout = runs[a.baseline]
            bper = statistics.median(bwalls) / len(problems)
            batch["baseline"] = {"path": a.baseline, "walls": bwalls, "cpus": bcpus,
                                 "per": bper, "ratio": bper / batch["per"],
                                 "same_output": bbout == bout}
            print(f"BASELINE {a.baseline} batch ({cfg}): {[f'{w:.3f}' for w in bwalls]} s",
                  flush=True)
        batches.append(batch)

    # --- solve_bvp
    sp = {}
    for tol in a.scipy_tol:
        recs = []
        t0 = time.perf_counter()
        for p in problems:
            recs.append(scipy_record(p, tol, a.scipy_max_nodes, a.samples))
        sp[tol] = recs
        loads[f"after solve_bvp tol {tol:g}"] = load()
        print(f"solve_bvp tol {tol:g}: {time.perf_counter() - t0:.1f} s, solved "
              f"{sum(x['ok'] for x in recs)}, median {fmt_t(med([x['time'] for x in recs]))}",
              flush=True)

    # --- accuracy against the reference (a lath configuration) and the tightest solve_bvp
    ref_key = next((m for m in methods if m.startswith(kind) and
                    (kind == "fem" and m == a.reference or
                     kind == "spectral" and float(m.split(":")[1]) == float(val))), None)
    if ref_key is None:
        sys.exit(f"reference {a.reference} not among {methods}")
    ref = {i: o for i, o in lath[ref_key].items() if o["ok"]}
    tight = min(a.scipy_tol)
    ref2 = {i: {"ok": True, "points": x["points"]} for i, x in enumerate(sp[tight]) if x["ok"]}
    n = len(problems)

    def errs(get, against=None):
        against = ref if against is None else against
        e, other = [], []
        for i in range(n):
            x = get(i)
            if x is None or i not in against:
                continue
            d = maxd(x, against[i]["points"], problems[i]["length"])
            (other if d > BRANCH else e).append((i, d))
        return e, other

    rows = []
    for key in methods:
        res = lath[key]
        get = (lambda res: lambda i: res[i]["points"] if res.get(i, {}).get("ok") else None)(res)
        e, other = errs(get) if key != ref_key else ([], [])
        e2, _ = errs(get, ref2)
        ok = [res[i] for i in range(n) if res[i]["ok"]]
        est_ratio = [res[i]["error_estimate"] / d for i, d in e
                     if res[i]["error_estimate"] is not None and d > 0]
        if key.startswith("fem"):
            label = f"lath::space::fem degree {key.split(':')[1]}, {key.split(':')[2]} spans"
        else:
            label = f"lath::space::bvp tol {float(key.split(':')[1]):g}"
        if key == ref_key:
            label += " (reference)"
        rows.append({
            "solver": label, "vs_scipy_med": med([d for _, d in e2]),
            "vs_scipy_max": max([d for _, d in e2], default=math.nan),
            "key": key, "solved": len(ok),
            "time": med([o["time_s"] for o in ok]),
            "time_estimate": med([o["time_estimate_s"] for o in ok]),
            "err_med": med([d for _, d in e]), "err_max": max([d for _, d in e], default=math.nan),
            "other": len(other), "compared": len(e),
            "estimate_med": med([o["error_estimate"] for o in ok]),
            "est_ratio": (min(est_ratio), med(est_ratio), max(est_ratio)) if est_ratio else None,
            "nodes": med([o["nodes"] for o in ok]),
            "iterations": med([o["iterations"] for o in ok]),
        })
    for tol in a.scipy_tol:
        recs = sp[tol]
        get = (lambda recs: lambda i: recs[i]["points"] if recs[i]["ok"] else None)(recs)
        e, other = errs(get)
        e2, _ = errs(get, ref2) if tol != tight else ([], [])
        shots = [shoot(problems[i], recs[i]["start"], recs[i]["force"])
                 for i in range(n) if recs[i]["ok"]]
        rows.append({
            "solver": f"solve_bvp tol {tol:g}", "key": f"scipy:{tol:g}",
            "vs_scipy_med": med([d for _, d in e2]),
            "vs_scipy_max": max([d for _, d in e2], default=math.nan),
            "solved": sum(x["ok"] for x in recs),
            "time": med([x["time"] for x in recs if x["ok"]]),
            "time_all": med([x["time"] for x in recs]),
            "cpu": med([x["cpu"] for x in recs if x["ok"]]),
            "err_med": med([d for _, d in e]), "err_max": max([d for _, d in e], default=math.nan),
            "other": len(other), "compared": len(e),
            "other_lines": [i + 1 for i, _ in other],
            "shoot_med": med(shots), "shoot_max": max(shots, default=math.nan),
            "nodes": med([x["nodes"] for x in recs if x["ok"]]),
            "status": {str(s): sum(x["status"] == s for x in recs) for s in range(4)},
        })

    # --- report
    lines = []
    w = lines.append
    w(f"Machine: {info['cpu']}, {info['nproc']} logical CPUs; {info['platform']}")
    w(f"Python {info['python']}, numpy {info['numpy']}, scipy {info['scipy']}")
    w(f"Problems: {a.n} random clamped 3D DES problems (seed {a.seed}; alternately quadratic "
      f"natural curvature and perturbed helices, L = beta = 1, no torque) plus R5 (helix, L = 3) "
      f"and R6 (torque -0.85, L = 2): {n} lines; {a.samples} samples per curve")
    w(f"Reference: lath `{ref_key}`; accuracy = max over the samples of |r - r_ref| / L over "
      f"the problems both solved (a difference > {BRANCH} counts as another equilibrium); "
      f"second reference: solve_bvp tol {tight:g}")
    w("")
    w("| solver | solved | median time per problem | with error estimate | median error vs "
      f"reference | max | other equilibrium | vs solve_bvp {tight:g} median / max | median "
      "error estimate | estimate / error (min / median / max) | nodes | Newton its |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r_ in rows:
        if not r_["key"].startswith("scipy"):
            er = r_["est_ratio"]
            ers = f"{er[0]:.2g} / {er[1]:.2g} / {er[2]:.2g}" if er else "-"
            w(f"| {r_['solver']} | {r_['solved']} | {fmt_t(r_['time'])} | "
              f"{fmt_t(r_['time_estimate'])} | {fmt_e(r_['err_med'])} | {fmt_e(r_['err_max'])} | "
              f"{r_['other']} | {fmt_e(r_['vs_scipy_med'])} / {fmt_e(r_['vs_scipy_max'])} | "
              f"{fmt_e(r_['estimate_med'])} | {ers} | {r_['nodes']} | {r_['iterations']} |")
    for b in batches:
        w(f"| `lath batch` {b['label']} (whole process / {n}, default threads, {a.samples} "
          f"samples) | {b['ok']} | {fmt_t(b['per'])} (CPU {fmt_t(b['cpu_per'])}) | | | | | | | "
          "| | |")
    w("")
    w("| solver | solved | median time (solved) | median time (all calls) | CPU median | median "
      "error vs reference | max | other equilibrium | vs tightest solve_bvp median / max | "
      "shooting miss median / max | nodes |")
    w("|---|---|---|---|---|---|---|---|---|---|---|")
    for r_ in rows:
        if r_["key"].startswith("scipy"):
            w(f"| {r_['solver']} | {r_['solved']} | {fmt_t(r_['time'])} | "
              f"{fmt_t(r_['time_all'])} | {fmt_t(r_['cpu'])} | {fmt_e(r_['err_med'])} | "
              f"{fmt_e(r_['err_max'])} | {r_['other']} {r_['other_lines'] or ''} | "
              f"{fmt_e(r_['vs_scipy_med'])} / {fmt_e(r_['vs_scipy_max'])} | "
              f"{fmt_e(r_['shoot_med'])} / {fmt_e(r_['shoot_max'])} | {r_['nodes']} |")
    w("")
    w("Ratios (solve_bvp median time over the solved problems / lath median time):")
    w("")
    fems = [r_ for r_ in rows if not r_["key"].startswith("scipy")]
    hdr = "| solve_bvp | " + " | ".join(f"{r_['key']} (err {fmt_e(r_['err_med'])})"
                                         for r_ in fems) + " | " + \
        " | ".join(f"lath batch {b['cfg']}" for b in batches) + " |"
    w(hdr)
    w("|" + "---|" * (len(fems) + len(batches) + 1))
    for r_ in rows:
        if r_["key"].startswith("scipy"):
            cells = [f"{r_['time'] / f['time']:.1f}x" if f["time"] == f["time"] else "-"
                     for f in fems]
            w(f"| {r_['solver']} (err {fmt_e(r_['err_med'])}) | " + " | ".join(cells) + " | " +
              " | ".join(f"{r_['time'] / b['per']:.1f}x" for b in batches) + " |")
    w("")
    w("solve_bvp status counts (0 ok, 1 max nodes, 2 singular Jacobian, 3 bc_tol not met): " +
      "; ".join(f"{r_['solver']}: {r_['status']}" for r_ in rows if "status" in r_) +
      f" (max_nodes {a.scipy_max_nodes})")
    w("")
    for b in batches:
        w(f"`lath batch` {b['cfg']} wall clock (s), {a.batch_repeat} runs: " +
          ", ".join(f"{x:.3f}" for x in b["walls"]) + "; CPU (s): " +
          ", ".join(f"{x:.3f}" for x in b["cpus"]))
        w("")
        if "baseline" in b:
            x = b["baseline"]
            w(f"BASELINE `{x['path']}`, `lath batch` {b['cfg']} run alternately with this "
              f"build's (the runs above, the same load): median per problem {fmt_t(x['per'])} "
              f"against this build's {fmt_t(b['per'])}: BASELINE / this build "
              f"{x['ratio']:.3f}; wall clock (s) " + ", ".join(f"{v:.3f}" for v in x["walls"]) +
              f"; output {'the same' if x['same_output'] else 'different'} bytes")
            w("")
    w("")
    w("1-minute load average: " + ", ".join(f"{k} {v:.2f}" for k, v in loads.items()))
    w("")
    fails = [(m, i + 1, lath[m][i].get("error")) for m in lath for i in range(n)
             if not lath[m][i]["ok"]]
    w(f"lath failures: {len(fails)}")
    for m, line, err in fails:
        w(f"- {m} line {line} ({names[line - 1]}): {err}")
    w("")
    w("Per-problem (the R cases): " + "; ".join(
        f"{names[i]}: " + ", ".join(
            f"{r_['key']} {fmt_e(d)}" for r_ in rows for d in [per_problem(r_, i, lath, sp, ref,
                                                                            problems)])
        for i in (n - 2, n - 1)))
    report = "\n".join(lines)
    print()
    print(report)
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write(report + "\n")
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump({"machine": info, "args": vars(a), "rows": rows, "batches": batches, "lath_inprocess": summaries, "load_average": loads,
                   "names": names}, f, indent=1, default=float)


def per_problem(row, i, lath, sp, ref, problems):
    """The error of one solver on problem i against the reference (NaN if either failed)."""
    if i not in ref or not ref[i]["ok"]:
        return float("nan")
    if not row["key"].startswith("scipy"):
        o = lath[row["key"]].get(i)
        pts = o["points"] if o and o["ok"] else None
    else:
        o = sp[float(row["key"].split(":")[1])][i]
        pts = o["points"] if o["ok"] else None
    if pts is None:
        return float("nan")
    return maxd(pts, ref[i]["points"], problems[i]["length"])


if __name__ == "__main__":
    main()
