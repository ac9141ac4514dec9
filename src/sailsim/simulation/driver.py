"""Deployment and retraction time simulation (theory §7, §8.2) → :class:`xarray.Dataset`.

:func:`simulate` integrates M_eq q̈ + G_eq q̇ + K_eq q = 0 along a prescribed profile L(t) with
Newmark-β (default average acceleration, β = ¼, γ = ½) on the time-varying matrices. For the full
sail the hot loop is :func:`sailsim.kernels.newmark.newmark_sail_c4`: M, G, K are block-circulant
under the 90° rotation (:mod:`sailsim.model.symmetry`), so the state is integrated in block-Fourier
coordinates, where the system splits exactly into independent blocks. Layouts without the symmetry
use :func:`~sailsim.kernels.newmark.newmark_sail` (an exact block elimination in system
coordinates); ``method="dense"`` runs the dense LAPACK reference. All equal the dense direct solve
to solver precision.
The run is done in chunks of steps, so memory stays flat in the number of steps apart from the
saved samples.

The integrators are small objects (:mod:`sailsim.simulation.integrators`), their kernels' constants
are prepared in :mod:`sailsim.simulation.operators`; the result, which holds q, q̇, L, L̇, boom-tip
and free-edge deflections and the energies of theory §5, is built in
:mod:`sailsim.simulation.dataset`. This module also holds the reduced basis of theory §8.2
(:class:`ReducedBasis`) and the run from a configuration (:func:`simulate_config`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import xarray as xr

from ..errors import SailsimError, SimulationError
from ..execution.interrupts import check_interrupted
from ..kernels import newmark as kernels
from ..limits import check_simulation_size
from ..model.initial import InitialState, initial_state_from_config
from ..model.profiles import Profile, profile_from_config
from ..model.system import DENSIFY_LIMIT, SailModel
from .dataset import build_dataset
from .integrators import NewmarkStep

IntegratorName = Literal["auto", "symmetric", "structured", "dense", "sparse"]
METHODS = ("auto", "symmetric", "structured", "dense", "sparse")
#: "auto" integrates a finite-element model above this size with the sparse Newmark of
#: :mod:`sailsim.simulation.bordered_newmark` (below it the densified C4 kernel is faster).
#: Measured on the paper's deployment, 3 s at Δt = 1e-3 s, setup included (2-core machine,
#: ``benchmarks/bench_bordered.py`` section 5, with the per-step border preconditioner):
#: C4 ÷ bordered time 0.32 at 128 DOF (P2 N = 4), 0.88 at 280 (P2 N = 6), 1.43 at 380
#: (P2 N = 7), 1.77 at 436 (P3 N = 5), 2.27 at 496 (P2 N = 8).
SPARSE_SIMULATION_MIN = 300


@dataclass(frozen=True)
class ReducedBasis:
    """A fixed Ritz basis V (n̄ × r) for the time simulation of a large model (theory §8.2).

    In hat coordinates any fixed combination of the shape functions is itself a quasi-modal
    basis, so the projected equations Vᵀ M V z̈ + Vᵀ G V ż + Vᵀ K V z = 0 are the same method
    on a smaller basis: the nine constants project once, U_c ↦ Vᵀ U_c V, and the per-step cost
    is that of an r-DOF dense model. V holds the ``modes`` lowest modes of the model at the
    initial length L(0) (so its lowest frequencies there are exact) and, appended, the parts of
    the initial displacement and velocity outside their span (M(L(0))-orthonormalised): the
    initial state is represented exactly. (:func:`reduced_basis` can add modes at other
    lengths; on the paper's deployment that made the result worse, theory §8.2.)"""

    vectors: np.ndarray  # (n̄, r), M(L(0))-orthonormal columns
    modes: int  # how many of them are modes (the rest: the initial state)
    stack: np.ndarray  # (9, r, r) projected constants
    gyro_stack: np.ndarray  # (9, r, r) projected gyroscopic constants

    def project(self, mass, x: np.ndarray) -> np.ndarray:
        """Coordinates z of x in the basis (M-orthogonal projection)."""
        return self.vectors.T @ (mass @ x)


def reduced_basis(model: SailModel, lengths, modes: int, extra=()) -> ReducedBasis:
    """:class:`ReducedBasis` of the ``modes`` lowest modes at each of ``lengths`` (a length or
    a sequence; the first is the reference for the M-orthonormalisation) plus ``extra``
    vectors; directions already spanned (to 1e-10) are dropped."""
    import scipy.sparse as sp

    from ..modal import solve_symmetric_pencil, sparse_lowest_modes
    from ..model.layout import arrow_partition

    if not isinstance(modes, (int, np.integer)) or not 1 <= modes <= model.size:
        raise SailsimError(
            f"deployment.reduced_modes = {modes!r}: must be an integer from 1 to {model.size}"
        )
    lengths = [float(x) for x in np.atleast_1d(lengths)]
    dense = (lambda a: a.toarray()) if model.constants.sparse else np.asarray
    blocks = []
    for length in lengths:
        M, _, K = model.matrices(length)
        if model.constants.sparse and modes < model.size - 2:
            blocks.append(sparse_lowest_modes(K, M, int(modes), arrow_partition(model.dofs))[1])
        else:
            blocks.append(solve_symmetric_pencil(dense(K), dense(M))[1][:, :modes])
    M = model.matrices(lengths[0])[0]
    V = blocks[0]  # M(L_0)-orthonormal modes: kept as they are (their frequencies exactly)
    for x in [*(b.T for b in blocks[1:]), *(np.atleast_2d(e) for e in extra)]:
        for col in np.asarray(x, dtype=float):  # M-Gram–Schmidt, twice for stability
            norm0 = np.sqrt(col @ (M @ col))
            if norm0 == 0:
                continue
            for _ in range(2):
                col = col - V @ (V.T @ (M @ col))
            norm = np.sqrt(col @ (M @ col))
            if norm > 1e-10 * norm0:
                V = np.hstack([V, (col / norm)[:, None]])
    if sp.issparse(M):
        V = np.ascontiguousarray(V)

    def project(stack):
        return np.ascontiguousarray(np.stack([V.T @ (u @ V) for u in stack]))

    return ReducedBasis(
        V, int(modes), project(model.constants.stack), project(model.gyroscopic_constants())
    )


def _chunk_steps(output_every: int, target: int = 10_000) -> int:
    return output_every * max(1, math.ceil(target / output_every))


def simulate(
    model: SailModel,
    profile: Profile,
    initial: InitialState | tuple[np.ndarray, np.ndarray],
    *,
    time_step: float = 1e-4,
    duration: float | None = None,
    output_every: int = 100,
    beta: float = 0.25,
    gamma: float = 0.5,
    method: IntegratorName = "auto",
    progress: Callable[[int], None] | None = None,
    config_toml: str | None = None,
    reduced_modes: int | None = None,
    allow_large: bool = False,
) -> xr.Dataset:
    """Integrate the sail along ``profile`` from ``initial`` (q̄(0), q̄̇(0)).

    M_eq q̈ + G_eq q̇ + K_eq q = 0 with Newmark-β on the time-varying matrices (theory §7,
    §8.2; module docstring). If ``model`` has no prestress reference length L0, L0 = L(0)
    (theory §2).

    Parameters
    ----------
    model : SailModel
        The sail.
    profile : Profile
        The prescribed boom length L(t) (:mod:`sailsim.model.profiles`).
    initial : InitialState or tuple of numpy.ndarray
        q̄(0) [m] and q̄̇(0) [m/s], each of length n̄.
    time_step : float, default 1e-4
        Δt [s].
    duration : float, optional
        Simulated time [s]; default the profile's duration (the profile holds its final
        length afterwards). The run ends at the last output instant ≤ duration; with the
        default, at the first one ≥ the profile's duration, so that it ends on the
        profile's final length (:func:`step_count`).
    output_every : int, default 100
        Save every N-th step (t = 0 is always saved).
    beta : float, default 0.25
        Newmark β (average acceleration ¼, with γ = ½ unconditionally stable).
    gamma : float, default 0.5
        Newmark γ.
    method : {"auto", "symmetric", "structured", "dense", "sparse"}, default "auto"
        "symmetric" (Fourier blocks of the 4-fold rotational symmetry, the fastest),
        "structured" (exact block elimination in system coordinates), "dense" (LAPACK
        reference), "sparse" (a finite-element model's sparse constants,
        :mod:`sailsim.simulation.bordered_newmark`) or "auto" (default: "symmetric" where the
        sail has the symmetry, else "structured"; "sparse" for a finite-element model above
        SPARSE_SIMULATION_MIN DOF); all equal the dense direct solve to solver precision.
    progress : callable, optional
        Called with the number of steps done after each chunk.
    config_toml : str, optional
        The resolved configuration, stored as the ``config`` attribute.
    reduced_modes : int, optional
        Integrate on a :class:`ReducedBasis` of this many modes at L(0) (plus the initial
        state), with the dense kernel; default None = the full model (a finite-element
        model's sparse constants are densified, up to DENSIFY_LIMIT DOF). The count is a
        discretisation setting like the mesh, and a poor one for boom-driven responses: the
        booms' modes lie inside the membrane's spectrum (theory §8.2), so check convergence
        in it.
    allow_large : bool, default False
        Run beyond the memory and step limits of :mod:`sailsim.limits`, which are otherwise
        checked before anything is allocated.

    Returns
    -------
    xarray.Dataset
        q, q̇, L, L̇, L̈, the boom-tip and free-edge deflections and the energies on
        ``time``, with units and the run's settings as attributes
        (:mod:`sailsim.simulation.dataset`).

    Raises
    ------
    SimulationError
        With the partial result, when the state or the energy becomes non-finite.
    SailsimError
        For settings out of range (a step, a duration, a method the model cannot use).
    """
    dt = _check_positive("time step", time_step, "s")
    cover = duration is None  # the whole profile: end on its final length
    duration = profile.duration if duration is None else _check_positive("duration", duration, "s")
    if not isinstance(output_every, (int, np.integer)) or output_every < 1:
        raise SailsimError(f"output_every = {output_every!r} must be an integer >= 1")
    if not (0 < beta <= 0.5 and 0.5 <= gamma <= 1.0):
        raise SailsimError(f"Newmark beta = {beta}, gamma = {gamma}: need 0 < β ≤ ½ ≤ γ ≤ 1")
    if method not in METHODS:
        raise SailsimError(f"method = {method!r}: expected one of {', '.join(METHODS)}")
    check_simulation_size(dt, duration, int(output_every), model.size, allow_large)
    n_steps = step_count(duration, dt, int(output_every), cover=cover)
    n_samples = n_steps // output_every
    if not isinstance(initial, InitialState):
        initial = InitialState(*initial)
    initial.check(model)
    if model.params.prestress_reference_length is None:
        model = model.with_parameters(prestress_reference_length=profile.initial_length)

    model, integrator, reduction = _choose_integrator(
        model, method, reduced_modes, initial, profile
    )
    q, v = initial.displacement.copy(), initial.velocity.copy()
    if reduction is not None:
        M_full = model.matrices(float(profile.evaluate(0.0)[0]))[0]
        q, v = reduction.project(M_full, q), reduction.project(M_full, v)
    n = q.size
    a = _initial_acceleration(model, reduction, profile, q, v)
    out_q = np.empty((n_samples + 1, n))
    out_v = np.empty((n_samples + 1, n))
    out_q[0], out_v[0] = q, v
    integrator.start(q, v, a)
    step = NewmarkStep(dt, float(beta), float(gamma), int(output_every))

    chunk = _chunk_steps(output_every)
    done, saved, status = 0, 1, kernels.OK
    while done < n_steps and status == kernels.OK:
        check_interrupted()  # a signal whose exception was swallowed ends the run here
        m = min(chunk, n_steps - done)
        t_next = (done + 1 + np.arange(m)) * dt
        k = m // output_every
        steps, status = integrator.run_chunk(
            model.coefficients(*profile.evaluate(t_next)),
            step,
            out_q[saved : saved + k],
            out_v[saved : saved + k],
        )
        saved += steps // output_every
        done += steps
        if progress is not None:
            progress(steps)

    attrs = {
        "time_step_s": dt,
        "output_every": int(output_every),
        "newmark_beta": float(beta),
        "newmark_gamma": float(gamma),
        "steps": int(done),
        "solver": integrator.solver,
        "profile": profile.describe(),
    }
    out_q, out_v = out_q[:saved], out_v[:saved]
    if reduction is not None:
        out_q, out_v = out_q @ reduction.vectors.T, out_v @ reduction.vectors.T
        attrs.update(
            solver=f"reduced basis ({reduction.modes} modes at L = "
            f"{float(profile.evaluate(0.0)[0]):g} m + initial state, "
            f"{reduction.vectors.shape[1]} vectors), dense LAPACK",
            reduced_modes=reduction.modes,
        )
    ds = build_dataset(model, profile, out_q, out_v, output_every * dt, attrs, config_toml)
    if status == kernels.OK and not np.all(np.isfinite(ds["energy"].values)):
        # the state stayed finite but its energy overflowed (e.g. a huge initial condition)
        first = int(np.flatnonzero(~np.isfinite(ds["energy"].values))[0])
        message = (
            f"integration stopped: non-finite energy at t = {first * output_every * dt:.6g} s "
            f"(sample {first}); the state is too large to represent its energy"
        )
        ds.attrs.update(complete=0, status=f"incomplete: {message}")
        raise SimulationError(message, ds)
    if status != kernels.OK:
        t_fail = (done + 1) * dt
        L_fail = float(profile.evaluate(t_fail)[0])
        what = "non-finite state" if status == kernels.NON_FINITE else "singular effective matrix"
        message = (
            f"integration stopped: {what} at t = {t_fail:.6g} s (L = {L_fail:.6g} m, step "
            f"{done + 1}); try a smaller time step"
        )
        ds.attrs.update(complete=0, status=f"incomplete: {message}")
        raise SimulationError(message, ds)
    return ds


def _choose_integrator(model: SailModel, method: str, reduced_modes, initial, profile):
    """The integrator ``method`` names for ``model`` ("auto": the symmetric one where the sail
    has the 4-fold symmetry, else the structured one; the sparse one for a finite-element
    model above SPARSE_SIMULATION_MIN DOF), with the model it integrates (densified where a
    dense kernel integrates a finite-element model) and the reduced basis, if any."""
    from .integrators import INTEGRATORS, DenseNewmark, StructuredNewmark, SymmetricNewmark

    if method == "sparse" and not model.constants.sparse:
        raise SailsimError("method = 'sparse' needs a finite-element model (sparse constants)")
    if reduced_modes is not None:
        L0 = float(profile.evaluate(0.0)[0])
        reduction = reduced_basis(
            model, L0, reduced_modes, extra=(initial.displacement, initial.velocity)
        )
        return model, DenseNewmark(model, reduction.stack, reduction.gyro_stack), reduction
    if model.constants.sparse:
        if method == "auto" and model.size > SPARSE_SIMULATION_MIN:
            method = "sparse"
        if method != "sparse":
            if model.size > DENSIFY_LIMIT:
                raise SailsimError(
                    f"the full {model.size}-DOF finite-element model is too large for the dense "
                    f"integrators (limit {DENSIFY_LIMIT} DOF): use method 'sparse', a coarser "
                    "mesh, or deployment.reduced_modes (theory §8.2)"
                )
            model = model.densified()  # exact: the C4 Fourier kernel on the full model
    if method == "auto":
        try:
            return model, SymmetricNewmark.prepare(model), None
        except SailsimError:
            return model, StructuredNewmark.prepare(model), None
    return model, INTEGRATORS[method].prepare(model), None


def _initial_acceleration(model, reduction, profile, q, v) -> np.ndarray:
    """q̈(0) from the equations of motion at t = 0: M a = −(G v + K q) (on the reduced basis's
    projected constants where there is one)."""
    L0, Ld0, Ldd0 = (float(x) for x in profile.evaluate(0.0))
    if reduction is not None:
        c_m, c_g, c_k = model.coefficients(L0, Ld0, Ldd0)
        M = np.tensordot(c_m, reduction.stack, axes=1)
        G = np.tensordot(c_g, reduction.gyro_stack, axes=1)
        K = np.tensordot(c_k, reduction.stack, axes=1)
    else:
        M, G, K = model.matrices(L0, Ld0, Ldd0)
    if hasattr(M, "tocsc"):  # a finite-element model's arrow (theory §6): the bordered solver
        from ..linalg import BorderedSolver
        from ..model.layout import arrow_partition

        return BorderedSolver(M, *arrow_partition(model.dofs)).solve(-(G @ v + K @ q))
    return np.linalg.solve(M, -(G @ v + K @ q))


def _check_positive(name: str, value, unit: str) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise SailsimError(f"{name} = {value!r} is not a number") from None
    if not math.isfinite(value) or value <= 0:
        raise SailsimError(f"{name} = {value!r} {unit} must be a finite number > 0")
    return value


def step_count(duration: float, dt: float, output_every: int, cover: bool = False) -> int:
    """The time steps :func:`simulate` takes: ⌊duration/Δt⌋ (to rounding), cut to whole
    output samples; fewer than one sample is an error. ``cover`` (a run over the whole
    profile): rounded up to whole output samples instead, so that the run reaches the end of
    a profile whose duration is not a whole number of output intervals (the profile holds
    its final length after it: the last sample is on the final length)."""
    if cover:
        per_sample = dt * output_every
        n_samples = max(1, math.ceil(duration / per_sample * (1 - 1e-12)))
        return n_samples * output_every
    n_samples = int(math.floor(duration / dt * (1 + 1e-12))) // output_every
    if n_samples < 1:
        raise SailsimError(
            f"duration {duration:g} s is shorter than one output interval "
            f"({output_every} × {dt:g} s)"
        )
    return n_samples * output_every


@dataclass(frozen=True)
class SimulationPlan:
    """What a configured deployment will run, known before it runs: the configuration, the
    model, the profile, the simulated span, the step count and, for a long legal run, the
    resource note (:func:`sailsim.limits.check_simulation_size`). :meth:`run` runs it: the
    one way a configuration becomes a simulation (``sailsim simulate``, the report and every
    campaign sample)."""

    conf: Any
    model: SailModel
    profile: Profile
    span_s: float
    steps: int
    note: str | None

    @property
    def end_note(self) -> str | None:
        """A note when the run stops short of an explicit ``deployment.duration_s`` that is
        not a whole number of output intervals (the run ends at the last sample before it);
        None otherwise. Over the whole profile the run covers it (:func:`step_count`)."""
        dep = self.conf.deployment
        end = self.steps * dep.time_step_s
        if end >= self.span_s * (1 - 1e-9):
            return None
        interval = dep.output_steps * dep.time_step_s
        length = float(self.profile.evaluate(end)[0])
        return (
            f"note: the run ends at t = {end:.6g} s (L = {length:.6g} m), "
            f"{self.span_s - end:.3g} s before deployment.duration_s = {self.span_s:g} s, "
            f"which is not a whole number of output intervals ({dep.output_steps} × "
            f"{dep.time_step_s:g} s = {interval:g} s)"
        )

    def run(
        self, *, method: IntegratorName = "auto", progress: Callable[[int], None] | None = None
    ) -> xr.Dataset:
        """Integrate the planned deployment; the resolved config is stored in
        ``attrs["config"]``."""
        dep = self.conf.deployment
        return simulate(
            self.model,
            self.profile,
            initial_state_from_config(self.model, dep),
            time_step=dep.time_step_s,
            duration=dep.duration_s,
            output_every=dep.output_steps,
            beta=dep.newmark_beta,
            gamma=dep.newmark_gamma,
            method=method,
            progress=progress,
            config_toml=self.conf.to_toml(),
            reduced_modes=dep.reduced_modes,
            allow_large=True,  # the plan checked the size against the config's limits
        )


def plan_simulation(
    conf, base_dir: str | Path | None = None, model: SailModel | None = None
) -> SimulationPlan:
    """Check the run's size against the resource limits (with the model's true size,
    finite-element meshes included) before any work, then build the configuration's model
    (unless ``model``, prebuilt for the same config, is given) and profile."""
    dep = conf.deployment
    profile = profile_from_config(dep.profile, base_dir)
    span = dep.duration_s or profile.duration
    note = check_simulation_size(
        dep.time_step_s, span, dep.output_steps, conf.model.size, conf.model.allow_large
    )
    steps = step_count(span, dep.time_step_s, dep.output_steps, cover=dep.duration_s is None)
    model = model if model is not None else model_from_config(conf, profile)
    return SimulationPlan(conf, model, profile, span, steps, note)


def model_from_config(conf, profile: Profile) -> SailModel:
    """The config's model with L0 = L(0) unless ``model.prestress_reference_length_m`` is set."""
    return conf.build_model(reference_length=profile.initial_length)


def simulate_config(
    conf,
    *,
    base_dir: str | Path | None = None,
    method: IntegratorName = "auto",
    progress: Callable[[int], None] | None = None,
    model: SailModel | None = None,
) -> xr.Dataset:
    """Run the deployment a :class:`~sailsim.config.SailConfig` describes (its
    ``[deployment]`` section): ``plan_simulation(conf, base_dir, model).run(...)``.
    ``model`` may pass a prebuilt model for the same config (to skip the quadrature).

    Parameters
    ----------
    conf : SailConfig
        The configuration.
    base_dir : str or pathlib.Path, optional
        Where a tabulated profile's relative file name is looked up (the configuration
        file's directory); default the working directory.
    method : {"auto", "symmetric", "structured", "dense", "sparse"}, default "auto"
        The integrator, as in :func:`simulate`.
    progress : callable, optional
        Called with the number of steps done after each chunk.
    model : SailModel, optional
        A model already built for ``conf``.

    Returns
    -------
    xarray.Dataset
        The result of :func:`simulate`, with the configuration in its ``config`` attribute.
    """
    return plan_simulation(conf, base_dir, model).run(method=method, progress=progress)
