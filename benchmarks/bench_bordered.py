"""Benchmark of the bordered (arrow) solver of the finite-element models (issue 18).

All in one process, P2 elements, paper-deployment / paper-validation / paper-stability
parameters as in benchmarks/bench_finite_element.py:

1. The sparse Newmark step (S = M + γΔt G + βΔt² K, Δt = 1e-3 s, L = 12 m, L̇ = 0.3 m/s, boom a's
   tip displaced as in the paper) at N = 8, 16, 32: today's path (one SuperLU of the whole S
   reused, iterative refinement to 1e-13; ``newmark_sparse``) against the
   bordered one (``newmark_bordered`` with the model's dofs: bordered LU reused, GCR to 1e-13),
   each per step including its factorizations, against the floor: one solve with SuperLU
   factors of the membrane blocks alone (the boom coordinates taken out; the faster of the
   whole membrane block and of one quadrant's block solving the four quadrants at once).
2. ``modes`` (6 lowest, Tab. 2's length) and the frozen rightmost 10 (100 m, 0.7 m/s, 191 Pa)
   at N = 16 and 32, today's sparse paths (one SuperLU of the whole matrix, selected by
   withholding the partitions) against the bordered ones.
3. Cost against DOF.
4. Where a step's time goes: one bordered solve, one quadrant-local product, the assembly of
   one matrix's local values, each timed alone in a compiled loop (P2 N = 16).
5. The densified C4 kernel against the bordered Newmark on a 3 s paper deployment between 128
   and 496 DOF: the crossover that sets ``SPARSE_SIMULATION_MIN``.

Targets (issue 18), printed met/missed: Newmark step ≤ 0.4 ms at N = 16 (2000 DOF), ≤ 1.5 ms
at N = 32 (8080 DOF), within 3× of the floor; frozen rightmost 10 at N = 16 ≤ 0.15 s; modes at
N = 32, n_B = 8 ≤ 1 s. The machine may be shared: each time is the median of ``--repeat``
runs (today's slow paths: fewer), and compile time is spent before any timing.

Run:  .venv/bin/python benchmarks/bench_bordered.py [--repeat 5] [--quick]
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import contextlib  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import scipy.sparse.linalg as sla  # noqa: E402

import sailsim  # noqa: E402
import sailsim.modal  # noqa: E402
import sailsim.stability.sparse  # noqa: E402
from sailsim.config import load_preset  # noqa: E402
from sailsim.linalg import BorderedSolver  # noqa: E402
from sailsim.model.initial import initial_state_from_config  # noqa: E402
from sailsim.model.layout import arrow_partition  # noqa: E402
from sailsim.model.profiles import ConstantRateProfile  # noqa: E402
from sailsim.model.symmetry import CyclicSymmetry  # noqa: E402
from sailsim.model.system import SailModel  # noqa: E402
from sailsim.simulation.bordered_newmark import newmark_bordered  # noqa: E402
from sailsim.simulation.sparse_newmark import newmark_sparse  # noqa: E402
from sailsim.stability import frozen_eigenvalues, frozen_model  # noqa: E402

TAB2 = 50.0 * math.sqrt(2.0)
DT, BETA, GAMMA = 1e-3, 0.25, 0.5


def median_time(fn, repeat: int):
    times, out = [], None
    for _ in range(max(repeat, 1)):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return float(np.median(times)), out


def verdict(ok: bool) -> str:
    return "met" if ok else "MISSED"


def fe_model(params, divisions, boom_modes=4):
    return SailModel.build(
        params,
        boom_modes=boom_modes,
        membrane_basis="finite-element",
        element_order=2,
        mesh_divisions=divisions,
    )


@contextlib.contextmanager
def superlu_paths():
    """Today's sparse paths: the analyses get no arrow partition and factor the whole matrix
    with one SuperLU (the code before the bordered solver)."""
    saved = (
        sailsim.modal.arrow_partition,
        sailsim.stability.sparse.arrow_partition,
        CyclicSymmetry.class_partition,
    )
    sailsim.modal.arrow_partition = lambda dofs: None
    sailsim.stability.sparse.arrow_partition = lambda dofs: None
    CyclicSymmetry.class_partition = lambda self: None
    try:
        yield
    finally:
        (
            sailsim.modal.arrow_partition,
            sailsim.stability.sparse.arrow_partition,
            CyclicSymmetry.class_partition,
        ) = saved


# -- 1. the Newmark step ------------------------------------------------------------------------
class NewmarkCase:
    def __init__(self, divisions: int, steps: int):
        conf = load_preset("paper-deployment")
        self.model = fe_model(conf.parameters(10.0), divisions)
        self.initial = initial_state_from_config(self.model, conf.deployment)
        profile = ConstantRateProfile(12.0, 0.3, 60.0)
        self.coefficients = self.model.coefficients(*profile.evaluate((1 + np.arange(steps)) * DT))
        M, G, K = self.model.matrices(*(float(x) for x in profile.evaluate(0.0)))
        q, v = self.initial.displacement, self.initial.velocity
        self.a0 = BorderedSolver(M, *arrow_partition(self.model.dofs)).solve(-(G @ v + K @ q))
        c_m, c_g, c_k = (c[0] for c in self.coefficients)
        stack, gyro = self.model.constants.stack, self.model.gyroscopic_constants()
        self.S = sum(
            (m + BETA * DT * DT * k) * u + GAMMA * DT * g * w
            for m, k, g, u, w in zip(c_m, c_k, c_g, stack, gyro, strict=True)
        )

    def run(self, steps: int, bordered: bool):
        """(seconds per step, state, q history) of ``steps`` steps from the initial state."""
        model = self.model
        q, v, a = self.initial.displacement.copy(), self.initial.velocity.copy(), self.a0.copy()
        out_q, out_v = np.empty((steps, model.size)), np.empty((steps, model.size))
        state: dict = {}
        c = [x[:steps] for x in self.coefficients]
        t = time.perf_counter()
        stacks = (model.constants.stack, model.gyroscopic_constants())
        if bordered:
            stacks = (*stacks, model.dofs)
        (newmark_bordered if bordered else newmark_sparse)(
            *stacks,
            *c,
            DT,
            BETA,
            GAMMA,
            q,
            v,
            a,
            1,
            out_q,
            out_v,
            state,
        )
        return (time.perf_counter() - t) / steps, state, out_q

    def floor(self, repeat: int) -> tuple[float, float, float, float]:
        """(floor [s], whole membrane block SuperLU solve [s], one quadrant's SuperLU solving the
        four quadrants [s]) and the compiled bordered solve of S [s]."""
        border, blocks = arrow_partition(self.model.dofs)
        membrane = np.concatenate(blocks)
        whole = sla.splu(self.S[membrane][:, membrane].tocsc(), permc_spec="MMD_AT_PLUS_A")
        quadrant = sla.splu(self.S[blocks[0]][:, blocks[0]].tocsc(), permc_spec="MMD_AT_PLUS_A")
        solver = BorderedSolver(self.S, border, blocks)
        rng = np.random.default_rng(0)
        b = rng.standard_normal(membrane.size)
        b4 = np.asfortranarray(rng.standard_normal((blocks[0].size, len(blocks))))
        full = rng.standard_normal(self.model.size)
        loops = 200
        t_whole = median_time(lambda: [whole.solve(b) for _ in range(loops)], repeat)[0] / loops
        t_quad = median_time(lambda: [quadrant.solve(b4) for _ in range(loops)], repeat)[0] / loops
        solver.solve(full)
        t_bord = median_time(lambda: [solver.solve(full) for _ in range(loops)], repeat)[0] / loops
        return min(t_whole, t_quad), t_whole, t_quad, t_bord


def newmark_benchmark(repeat: int, quick: bool) -> dict:
    print("1. Sparse Newmark step, P2, Δt = 1e-3 s, L = 12 m, L̇ = 0.3 m/s (per step, median)")
    targets = {16: 0.4e-3, 32: 1.5e-3}
    sizes = (8, 16) if quick else (8, 16, 32)
    old_steps = {8: 200, 16: 100, 32: 20}
    new_steps = {8: 3000, 16: 3000, 32: 1500}
    print(
        f"   {'N':>3} {'DOF':>5} {'today [ms]':>10} {'bordered [ms]':>13} {'ratio':>6} "
        f"{'floor [ms]':>10} {'/floor':>6} {'solve [ms]':>10} {'solves':>6} {'steps/LU':>8} "
        f"{'Δq':>8}"
    )
    out = {}
    NewmarkCase(4, 10).run(10, True)  # compile the kernels
    for n in sizes:
        case = NewmarkCase(n, new_steps[n])
        t_old, old_state, q_old = min(
            (case.run(old_steps[n], False) for _ in range(1 if n == 32 else min(repeat, 2))),
            key=lambda r: r[0],
        )
        runs = [case.run(new_steps[n], True) for _ in range(repeat)]
        t_new = float(np.median([r[0] for r in runs]))
        state, q_new = runs[0][1], runs[0][2]
        floor, t_whole, t_quad, t_solve = case.floor(repeat)
        diff = np.abs(q_new[: old_steps[n]] - q_old).max() / np.abs(q_old).max()
        per_lu = state["steps"] / max(state["factorizations"], 1)
        print(
            f"   {n:>3} {case.model.size:>5} {t_old * 1e3:10.2f} {t_new * 1e3:13.3f} "
            f"{t_old / t_new:6.1f} {floor * 1e3:10.3f} {t_new / floor:6.2f} "
            f"{t_solve * 1e3:10.3f} {state['sweeps'] / state['steps']:6.2f} {per_lu:8.0f} "
            f"{diff:8.1e}"
        )
        out[n] = (case.model.size, t_new)
        if n in targets:
            print(
                f"       target ≤ {targets[n] * 1e3:.1f} ms: {verdict(t_new <= targets[n])}; "
                f"within 3× of the floor: {verdict(t_new <= 3 * floor)}"
            )
        else:
            print(f"       within 3× of the floor: {verdict(t_new <= 3 * floor)}")
        print(
            f"       floor: SuperLU solve of the whole membrane block {t_whole * 1e3:.3f} ms, of "
            f"one quadrant's block for the 4 quadrants {t_quad * 1e3:.3f} ms"
        )
    print(
        "   today: one SuperLU of S (MMD_AT_PLUS_A) reused with iterative refinement, "
        f"{old_steps} steps incl. its factorizations;\n   bordered: "
        f"{new_steps} steps incl. factorizations; solve = one compiled bordered solve of S; "
        "solves = bordered solves per step;\n   Δq = max |q_bordered − q_today| over today's "
        "steps / max |q|"
    )
    return out


# -- 2. modes and the frozen rightmost 10 -------------------------------------------------------
def eigen_benchmark(repeat: int, quick: bool) -> dict:
    print(
        "\n2. modes (6 lowest at Tab. 2's length) and frozen rightmost 10 (100 m, 0.7 m/s, "
        "191 Pa), P2; median times"
    )
    validation = load_preset("paper-validation").parameters()
    stability = frozen_model(load_preset("paper-stability").build_model())
    sizes = (16,) if quick else (16, 32)
    out = {}
    print(
        f"   {'what':>12} {'n_B':>3} {'N':>3} {'DOF':>5} {'today [s]':>9} {'bordered [s]':>12} "
        f"{'ratio':>6} {'max rel diff':>12}"
    )
    for n in sizes:
        for nb in (4, 8):
            model = fe_model(validation, n, nb)
            t_build = median_time(lambda n=n, nb=nb: fe_model(validation, n, nb), 1)[0]
            sailsim.modes(model, TAB2, 6)
            t_new, new = median_time(lambda model=model: sailsim.modes(model, TAB2, 6), repeat)
            with superlu_paths():
                t_old, old = median_time(
                    lambda model=model: sailsim.modes(model, TAB2, 6), 1 if n == 32 else repeat
                )
            diff = np.abs(new.angular_frequencies / old.angular_frequencies - 1).max()
            print(
                f"   {'modes':>12} {nb:>3} {n:>3} {model.size:>5} {t_old:9.3f} {t_new:12.3f} "
                f"{t_old / t_new:6.1f} {diff:12.1e}   (model build {t_build:.2f} s)"
            )
            out[("modes", n, nb)] = t_new
            if n == 32 and nb == 8:
                print(
                    f"       target modes ≤ 1 s: {verdict(t_new <= 1.0)} "
                    f"(build + modes: {t_build + t_new:.2f} s)"
                )
        fe = frozen_model(fe_model(stability.params, n), prestress=191.0)
        frozen_eigenvalues(fe, 100.0, 0.7, count=10)
        t_new, new = median_time(lambda fe=fe: frozen_eigenvalues(fe, 100.0, 0.7, count=10), repeat)
        with superlu_paths():
            t_old, old = median_time(
                lambda fe=fe: frozen_eigenvalues(fe, 100.0, 0.7, count=10), 1 if n == 32 else repeat
            )
        diff = np.abs(new.eigenvalues - old.eigenvalues).max() / np.abs(old.eigenvalues).max()
        print(
            f"   {'frozen'.rjust(12)} {4:>3} {n:>3} {fe.size:>5} {t_old:9.3f} {t_new:12.3f} "
            f"{t_old / t_new:6.1f} {diff:12.1e}"
        )
        out[("frozen", n)] = t_new
        if n == 16:
            print(f"       target frozen ≤ 0.15 s: {verdict(t_new <= 0.15)}")
    return out


# -- 3. cost against DOF ------------------------------------------------------------------------
def scaling_table(steps: dict, eigen: dict, quick: bool) -> None:
    print("\n3. Cost against DOF (bordered paths; n_B = 4)")
    print(f"   {'N':>3} {'DOF':>5} {'step [ms]':>9} {'modes [s]':>9} {'frozen [s]':>10}")
    validation = load_preset("paper-validation").parameters()
    stability = frozen_model(load_preset("paper-stability").build_model())
    rows = []
    for n in (4, 8, 16) if quick else (4, 8, 16, 32):
        if n in steps:
            size, t_step = steps[n]
        else:
            case = NewmarkCase(n, 2000)
            t_step = case.run(2000, True)[0]
            size = case.model.size
        t_modes = eigen.get(("modes", n, 4))
        if t_modes is None:
            model = fe_model(validation, n)
            t_modes = median_time(lambda model=model: sailsim.modes(model, TAB2, 6), 3)[0]
        t_frozen = eigen.get(("frozen", n))
        if t_frozen is None:
            fe = frozen_model(fe_model(stability.params, n), prestress=191.0)
            t_frozen = median_time(lambda fe=fe: frozen_eigenvalues(fe, 100.0, 0.7, count=10), 3)[0]
        rows.append((size, t_step))
        print(f"   {n:>3} {size:>5} {t_step * 1e3:9.3f} {t_modes:9.3f} {t_frozen:10.3f}")
    sizes, times = np.array(rows).T
    slope = np.polyfit(np.log(sizes[1:]), np.log(times[1:]), 1)[0]
    print(f"   Newmark step ∝ DOF^{slope:.2f} from N = 8 up (a sparse solve: ≈ 1)")


# -- 4. where a step's time goes ----------------------------------------------------------------
def step_pieces(repeat: int) -> None:
    """The compiled pieces of one step at P2 N = 16, each timed alone in a compiled loop."""
    from sailsim.kernels import sparse_newmark as kernel
    from sailsim.kernels.bordered import bordered_solve
    from sailsim.kernels.jit import jit
    from sailsim.simulation.bordered_newmark import arrow_constants

    @jit
    def solves(reps, packed, rhs, out, work, border_rhs):
        for _ in range(reps):
            bordered_solve(packed, rhs, out, work, border_rhs)

    @jit
    def products(reps, lp_ptr, lp_idx, val, xl, loc, y):
        for _ in range(reps):
            kernel._local_product(lp_ptr, lp_idx, val, xl, loc, y)

    @jit
    def assemble(reps, lp_val, weights, out):
        for _ in range(reps):
            out[:] = 0.0
            for c in range(lp_val.shape[0]):
                u, w = lp_val[c], weights[c]
                for p in range(out.shape[0]):
                    out[p] += w * u[p]

    case = NewmarkCase(16, 5)
    model = case.model
    data = arrow_constants(model.constants.stack, model.gyroscopic_constants(), model.dofs)
    solver = BorderedSolver(case.S, data.border, data.blocks)
    rng = np.random.default_rng(0)
    rhs, out = rng.standard_normal((model.size, 1)), np.empty((model.size, 1))
    work, border_rhs = np.empty(solver.work_size(1)), np.empty((data.border.size, 1))
    xl, y = rng.standard_normal((data.loc.shape[1], data.loc.shape[0])), np.zeros(model.size)
    values = np.empty(data.lp_val.shape[1])
    weights = np.ones(data.lp_val.shape[0])
    runs = (
        (solves, (solver.packed, rhs, out, work, border_rhs)),
        (products, (data.lp_ptr, data.lp_idx, data.lp_val[0].copy(), xl, data.loc, y)),
        (assemble, (data.lp_val, weights, values)),
    )
    loops = 2000
    times = []
    for fn, fn_args in runs:
        fn(1, *fn_args)  # compile
        times.append(median_time(lambda fn=fn, fn_args=fn_args: fn(loops, *fn_args), repeat)[0])
    t_solve, t_product, t_assemble = (t / loops for t in times)
    print("\n4. Where a step's time goes (P2, N = 16, compiled pieces timed alone, median)")
    print(
        f"   one bordered solve {t_solve * 1e6:.0f} µs; one product with a quadrant-local "
        f"matrix over the 4 quadrants ({data.lp_idx.size} local nonzeros) "
        f"{t_product * 1e6:.0f} µs; one matrix's local values from its "
        f"{data.lp_val.shape[0]} constants {t_assemble * 1e6:.0f} µs.\n   A step: about 2 "
        "solves, 6 products (G q̇*, K q*, 2 history directions, 1 per solve), the values "
        "of S, G and K, and the border of the preconditioner."
    )


# -- 5. the densified C4 kernel against the bordered Newmark ------------------------------------
def crossover(quick: bool) -> None:
    """Time of a 3 s paper deployment (Δt = 1e-3 s, setup included) with the densified C4
    kernel and with the bordered Newmark around ``SPARSE_SIMULATION_MIN``."""
    from sailsim.model.profiles import profile_from_config
    from sailsim.simulation.driver import SPARSE_SIMULATION_MIN

    conf = load_preset("paper-deployment")
    profile = profile_from_config(conf.deployment.profile)
    print(
        "\n5. Densified C4 kernel against the bordered Newmark (paper deployment, 3 s, "
        f"Δt = 1e-3 s, setup included; 'auto' switches above {SPARSE_SIMULATION_MIN} DOF)"
    )
    print(f"   {'basis':>8} {'DOF':>5} {'C4 [s]':>7} {'bordered [s]':>12} {'C4/bordered':>11}")
    cases = ((2, 4), (2, 6), (2, 8)) if quick else ((2, 4), (2, 6), (2, 7), (3, 5), (2, 8))
    for order, divisions in cases:
        fe = SailModel.build(
            conf.parameters(profile.initial_length),
            membrane_basis="finite-element",
            element_order=order,
            mesh_divisions=divisions,
        )
        initial = initial_state_from_config(fe, conf.deployment)
        times = []
        for method in ("symmetric", "sparse"):
            sailsim.simulate(fe, profile, initial, time_step=1e-3, duration=0.2, method=method)
            times.append(
                median_time(
                    lambda fe=fe, initial=initial, method=method: sailsim.simulate(
                        fe, profile, initial, time_step=1e-3, duration=3.0, method=method
                    ),
                    2,
                )[0]
            )
        print(
            f"   {f'P{order} N={divisions}':>8} {fe.size:>5} {times[0]:7.2f} {times[1]:12.2f} "
            f"{times[0] / times[1]:11.2f}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="N ≤ 16 only")
    args = parser.parse_args()
    steps = newmark_benchmark(args.repeat, args.quick)
    eigen = eigen_benchmark(args.repeat, args.quick)
    scaling_table(steps, eigen, args.quick)
    step_pieces(args.repeat)
    crossover(args.quick)


if __name__ == "__main__":
    main()
