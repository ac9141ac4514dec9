"""The Newmark integrators of the time simulation as small objects (theory §8.2).

Every integrator solves the same step — M q̈ + G q̇ + K q = 0 at t_{n+1} with the Newmark-β
predictor and S = M + γΔt G + βΔt² K — and differs only in how it solves S a = f:

- :class:`SymmetricNewmark`: block-Fourier coordinates of the 4-fold rotational symmetry
  (theory §11), exact independent blocks (:func:`sailsim.kernels.newmark.newmark_sail_c4`);
- :class:`StructuredNewmark`: exact block elimination in system coordinates
  (:func:`sailsim.kernels.newmark.newmark_sail`);
- :class:`DenseNewmark`: the dense LAPACK reference (also the kernel of a reduced basis);
- :class:`SparseNewmark`: a finite-element model's sparse constants, the bordered (arrow)
  factorization of a reference step reused as the preconditioner of GCR
  (:mod:`sailsim.simulation.sparse_newmark`, :mod:`sailsim.simulation.bordered_newmark`).

An integrator is built for one model (``prepare``), takes the initial state in system
coordinates (``start``) and advances a chunk of steps whose coefficients the driver computes
(``run_chunk``), writing the saved samples in system coordinates. A new integrator is one
class here and one entry of :data:`INTEGRATORS`; :func:`sailsim.simulation.driver.simulate`
is only the loop over chunks.
"""

from __future__ import annotations

from typing import ClassVar, NamedTuple

import numpy as np

from ..errors import SailsimError
from ..kernels import newmark as kernels
from ..model.system import SailModel
from .operators import sail_kernel_data, symmetric_kernel_data


class NewmarkStep(NamedTuple):
    """The Newmark-β time step of a run: Δt [s], β, γ and the output stride."""

    dt: float
    beta: float
    gamma: float
    output_every: int


class Integrator:
    """The interface: ``name`` (the ``method`` that selects it), ``solver`` (the description
    stored in a result's ``solver`` attribute), ``needs_sparse`` / ``needs_dense``
    (capabilities: which models it integrates)."""

    name: ClassVar[str]
    solver: ClassVar[str]
    needs_sparse: ClassVar[bool] = False

    def __init__(self, model: SailModel) -> None:
        self.model = model

    @classmethod
    def prepare(cls, model: SailModel) -> Integrator:
        """The integrator for ``model`` (its constants arranged for the kernel)."""
        return cls(model)

    def start(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> None:
        """Take the initial state (system coordinates); it is advanced in place."""
        self.q, self.v, self.a = q, v, a

    def run_chunk(self, coefficients, step: NewmarkStep, out_q, out_v):
        """Advance over the steps whose coefficients (c_M, c_G, c_K) are the rows of
        ``coefficients``, saving every ``step.output_every``-th state into ``out_q, out_v``
        (system coordinates). Returns (steps done, kernel status)."""
        raise NotImplementedError


class SymmetricNewmark(Integrator):
    name = "symmetric"
    solver = "C4 block Fourier transform, block Schur elimination (exact)"

    def __init__(self, model: SailModel, data) -> None:
        super().__init__(model)
        self.data = data

    @classmethod
    def prepare(cls, model: SailModel) -> SymmetricNewmark:
        data = symmetric_kernel_data(model, sail_kernel_data(model))
        if data is None:
            raise SailsimError(
                f"method = 'symmetric' needs the 4-fold rotational symmetry of the full sail; "
                f"layout {model.layout.name!r} does not have it (use 'auto' or 'structured')"
            )
        return cls(model, data)

    def start(self, q, v, a) -> None:
        sd = self.data
        super().start(sd.to_fourier(q), sd.to_fourier(v), sd.to_fourier(a))

    def run_chunk(self, coefficients, step: NewmarkStep, out_q, out_v):
        c_m, c_g, c_k = coefficients
        dt, beta, gamma, output_every = step
        sd, k, n = self.data, out_q.shape[0], out_q.shape[1]
        four_q, four_v = np.empty((k, n)), np.empty((k, n))
        quad_coef, boom_coef = sd.coefficients(c_m, c_g, c_k)
        steps, status = kernels.newmark_sail_c4(
            sd.quad_const,
            quad_coef,
            sd.boom_const,
            boom_coef,
            dt,
            beta,
            gamma,
            self.q,
            self.v,
            self.a,
            output_every,
            four_q,
            four_v,
        )
        got = steps // output_every
        out_q[:got] = sd.from_fourier(four_q[:got])
        out_v[:got] = sd.from_fourier(four_v[:got])
        return steps, status


class StructuredNewmark(Integrator):
    name = "structured"
    solver = "block Schur elimination (exact)"

    def __init__(self, model: SailModel) -> None:
        super().__init__(model)
        self.data = sail_kernel_data(model)

    def run_chunk(self, coefficients, step: NewmarkStep, out_q, out_v):
        c_m, c_g, c_k = coefficients
        dt, beta, gamma, output_every = step
        kd = self.data
        return kernels.newmark_sail(
            kd.quad_mk,
            kd.quad_g,
            kd.boom_mk,
            kd.boom_g,
            kd.boom_weight,
            kd.quad_dofs,
            c_m,
            c_g,
            c_k,
            dt,
            beta,
            gamma,
            self.q,
            self.v,
            self.a,
            output_every,
            out_q,
            out_v,
        )


class DenseNewmark(Integrator):
    name = "dense"
    solver = "dense LAPACK"

    def __init__(self, model: SailModel, stack=None, gyro_stack=None) -> None:
        super().__init__(model)
        self.stack = model.constants.stack if stack is None else stack
        self.gyro_stack = model.gyroscopic_constants() if gyro_stack is None else gyro_stack

    def run_chunk(self, coefficients, step: NewmarkStep, out_q, out_v):
        c_m, c_g, c_k = coefficients
        dt, beta, gamma, output_every = step
        no_force = np.zeros((0, self.q.size))
        return kernels.newmark_dense(
            self.stack,
            self.gyro_stack,
            c_m,
            c_g,
            c_k,
            no_force,
            dt,
            beta,
            gamma,
            self.q,
            self.v,
            self.a,
            output_every,
            out_q,
            out_v,
        )


class SparseNewmark(Integrator):
    name = "sparse"
    solver = (
        "sparse Newmark (bordered: a reference step's quadrant factor with each step's own "
        "border, GCR to 1e-13)"
    )
    needs_sparse = True

    def __init__(self, model: SailModel) -> None:
        super().__init__(model)
        self.stack, self.gyro_stack = model.constants.stack, model.gyroscopic_constants()
        self.state: dict = {}  # the reference factorization, from one chunk to the next

    @classmethod
    def prepare(cls, model: SailModel) -> SparseNewmark:
        if not model.constants.sparse:
            raise SailsimError("method = 'sparse' needs a finite-element model (sparse constants)")
        return cls(model)

    def run_chunk(self, coefficients, step: NewmarkStep, out_q, out_v):
        c_m, c_g, c_k = coefficients
        dt, beta, gamma, output_every = step
        from .bordered_newmark import newmark_bordered

        m = c_m.shape[0]
        got, _ = newmark_bordered(
            self.stack,
            self.gyro_stack,
            self.model.dofs,
            c_m,
            c_g,
            c_k,
            dt,
            beta,
            gamma,
            self.q,
            self.v,
            self.a,
            output_every,
            out_q,
            out_v,
            self.state,
        )
        steps = got - got % output_every if got < m else got
        return steps, (kernels.OK if got == m else kernels.NON_FINITE)


#: every integrator, by the ``method`` name that selects it
INTEGRATORS: dict[str, type[Integrator]] = {
    cls.name: cls for cls in (SymmetricNewmark, StructuredNewmark, DenseNewmark, SparseNewmark)
}
