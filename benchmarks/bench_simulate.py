"""Benchmark: sailsim's deployment simulation against a straightforward NumPy Newmark loop.

The paper's asymmetric light case (paper-deployment preset: 80 DOF, Δt = 1e-4 s, 10 → 15 m
over 15 s, 150 000 steps). (a) sailsim.simulate (structured numba kernel; compile time
measured apart), (b) a NumPy loop that assembles M, G, K from the model's constants each step
and calls numpy.linalg.solve. Both run in this process; the tip histories are compared on the
baseline's steps. ``--steps N`` shortens the baseline (its time is extrapolated per step);
sailsim always runs the full case unless ``--sailsim-steps`` says otherwise.

    python benchmarks/bench_simulate.py [--steps 20000] [--repeat 3]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from sailsim import config as cfg
from sailsim.initial import initial_state_from_config
from sailsim.profiles import profile_from_config
from sailsim.simulate import model_from_config, simulate


def numpy_newmark(model, profile, q0, v0, dt, steps, beta=0.25, gamma=0.5, out_every=100):
    """Baseline: Newmark-β with the three matrices assembled by NumPy and a dense solve."""
    U = model.constants.stack
    Ug = model.gyroscopic_constants()
    L, Ld, Ldd = (float(x) for x in profile.evaluate(0.0))
    M, G, K = model.matrices(L, Ld, Ldd)
    q, v = q0.copy(), v0.copy()
    a = np.linalg.solve(M, -(G @ v + K @ q))
    tips = [model.tip_operator() @ q]
    op = model.tip_operator()
    for n in range(steps):
        t = (n + 1) * dt
        c_m, c_g, c_k = model.coefficients(*(float(x) for x in profile.evaluate(t)))
        M = np.tensordot(c_m, U, 1)
        G = np.tensordot(c_g, Ug, 1)
        K = np.tensordot(c_k, U, 1)
        q_star = q + dt * v + dt * dt * (0.5 - beta) * a
        v_star = v + dt * (1 - gamma) * a
        a = np.linalg.solve(M + gamma * dt * G + beta * dt * dt * K, -(G @ v_star + K @ q_star))
        q = q_star + beta * dt * dt * a
        v = v_star + gamma * dt * a
        if (n + 1) % out_every == 0:
            tips.append(op @ q)
    return np.array(tips)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=150_000, help="baseline steps")
    parser.add_argument("--sailsim-steps", type=int, default=150_000)
    parser.add_argument("--repeat", type=int, default=3, help="timed sailsim runs (best kept)")
    args = parser.parse_args()

    conf = cfg.load_preset("paper-deployment")
    dep = conf.deployment
    profile = profile_from_config(dep.profile)
    model = model_from_config(conf, profile)
    init = initial_state_from_config(model, dep)
    dt, every = dep.time_step_s, dep.output_every
    run = dict(time_step=dt, output_every=every)

    t0 = time.perf_counter()
    simulate(model, profile, init, duration=2 * every * dt, **run)  # compile or load cache
    warmup = time.perf_counter() - t0

    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        ds = simulate(model, profile, init, duration=args.sailsim_steps * dt, **run)
        times.append(time.perf_counter() - t0)
    fast = min(times)

    t0 = time.perf_counter()
    base_tips = numpy_newmark(model, profile, init.displacement, init.velocity, dt, args.steps,
                              out_every=every)  # fmt: skip
    base = time.perf_counter() - t0
    base_full = base / args.steps * args.sailsim_steps

    n = min(len(base_tips), ds.sizes["time"])
    ours = ds.tip_deflection.values[:n]
    gap = np.abs(ours - base_tips[:n]).max() / np.abs(base_tips[:n]).max()

    print(f"case: paper-deployment (light), {model.size} DOF, dt = {dt:g} s")
    print(f"sailsim first call (numba compile or cache load): {warmup:.2f} s")
    runs = ", ".join(f"{x:.3f}" for x in times)
    per_step = fast / args.sailsim_steps * 1e6
    print(
        f"sailsim {args.sailsim_steps} steps: best {fast:.3f} s of {runs}; {per_step:.2f} µs/step"
    )
    print(f"numpy baseline {args.steps} steps: {base:.2f} s ({base / args.steps * 1e6:.1f} "
          f"µs/step); extrapolated to {args.sailsim_steps}: {base_full:.1f} s")  # fmt: skip
    print(f"speed-up: {base_full / fast:.1f}x")
    print(f"tip histories over {n} samples: max |difference| / max |tip| = {gap:.2e}")
    peak_c = float(np.abs(ds.tip_deflection.sel(boom="c")).max())
    print(f"peak |tip c| = {peak_c:.6g} m; energy {float(ds.energy[0]):.6g} J at t = 0, "
          f"{float(ds.energy[-1]):.6g} J at t = {float(ds.time[-1]):g} s")  # fmt: skip


if __name__ == "__main__":
    main()
