"""The rightmost frozen eigenvalues of a large sparse model (theory §8.3), without forming any
dense 2n̄ × 2n̄ matrix.

The first-order problem λ E x = −F x on x = [q̇; q] (E = diag(M, M), F = [[G, K], [−M, 0]])
is shift-inverted about a real σ: (−F − σE) x = E y reduces, with v = y₂ + σq, to

    P(σ) q = −(M y₁ + (G + σM) y₂),   P(σ) = σ²M + σG + K,

one sparse LU of the n̄ × n̄ quadratic P(σ) per shift. Two questions use it:

* :func:`nearest_eigenvalues`: the eigenvalues nearest σ (Arnoldi on (A − σ)⁻¹);
* :func:`rightmost_eigenvalues`: Arnoldi on the Cayley transform C = (A − a)⁻¹(A + a) =
  I + 2a (A − a)⁻¹, a > 0, whose eigenvalues μ = (λ + a)/(λ − a) exceed 1 in
  modulus, |λ + a| > |λ − a|, exactly where Re λ > 0. The dominant |μ| therefore are the
  unstable eigenvalues, all of them before any stable one, and among real λ in (0, a) they
  rank by Re λ. a is chosen to the right of what is found (a ← 4 max Re λ while
  max Re λ > a/2), starting from a₀ = 4 (L̇/L) × (element order × mesh divisions), the scale
  at which the transport term makes the finest hub-localised membrane modes grow (theory §10).

What this certifies. The sign of the growth rate (unstable iff the top |μ| > 1) and the
unstable eigenvalues themselves: measured against the dense solver (P1/P2, N = 4, 8, the
paper's light and heavy cases, 10 Pa … 20 kPa) every unstable eigenvalue agrees to 1e-10.
For a *stable* model the dominant |μ| belong to the eigenvalues with the largest
Re λ/(a² + |Im λ|²) — the least damped relative to frequency — not necessarily to the largest
Re λ, which there is a high-frequency mode whose damping the discretisation sets
(the dense solver stays available for the full spectrum of models up to DENSIFY_LIMIT).
At L̇ = 0 the spectrum is ±iω exactly: it comes from the sparse modal solver instead.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla


@dataclass(frozen=True)
class SparseFrozen:
    eigenvalues: np.ndarray  # (count,) complex, descending real part
    right: np.ndarray | None  # (2n̄, count) on [q̇; q], unit 2-norm columns
    shift: float
    radius: float  # every eigenvalue with |λ − shift| < radius is among ``eigenvalues``


#: SuperLU column ordering: minimum degree on AᵀA + A suits the near-symmetric structure
#: (measured on P2, N = 32: 2–5× less fill and time than the default COLAMD).
PERMC_SPEC = "MMD_AT_PLUS_A"


def _one_pattern(*matrices) -> bool:
    """Whether CSR matrices have one pattern: equal indptr and indices arrays."""
    first = matrices[0]
    return all(
        sp.issparse(x)
        and x.format == "csr"
        and x.shape == first.shape
        and x.indices.shape == first.indices.shape
        and np.array_equal(x.indptr, first.indptr)
        and np.array_equal(x.indices, first.indices)
        for x in matrices
    )


def _shift_invert(mass, gyro, stiff, sigma: float, partition=None, *, identity=0.0, scale=1.0):
    """identity · y + scale · (A − σ)⁻¹ y as an operator ((A − σ)⁻¹ itself by default); with
    ``partition`` (border, blocks) P(σ) is factored by the bordered solver (theory §6) and the
    whole product runs in one compiled call
    (:func:`sailsim.kernels.bordered.shift_invert_apply`), else P(σ) by one SuperLU."""
    from .bordered import BorderedSolver

    n = mass.shape[0]
    dtype = np.result_type(mass.dtype, gyro.dtype, stiff.dtype, float)
    if _one_pattern(mass, gyro, stiff):  # the symmetry classes: combine the data alone
        pattern = (mass.indices, mass.indptr)
        quadratic = sp.csr_matrix(
            (sigma * sigma * mass.data + sigma * gyro.data + stiff.data, *pattern), mass.shape
        )
        coupled = sp.csr_matrix((gyro.data + sigma * mass.data, *pattern), mass.shape)
    else:
        quadratic = sigma * sigma * mass + sigma * gyro + stiff
        coupled = (gyro + sigma * mass).tocsr()
    if partition is not None:
        from ..kernels.bordered import shift_invert_apply

        solver = BorderedSolver(quadratic, *partition)
        rows = sp.hstack([mass, coupled], format="csr")  # B = [M, G + σM]: rhs = B y
        rows.sum_duplicates()
        unsigned_indices = rows.indices.astype(np.uint64)  # see linalg.bordered._INDEX
        buffers: dict = {}
        base = np.result_type(solver.dtype, rows.dtype)

        def matvec(y):
            y = np.asarray(y).ravel()
            kind = base if y.dtype == base else np.result_type(base, y.dtype)
            if y.dtype != kind or not y.flags.c_contiguous:
                y = np.ascontiguousarray(y, dtype=kind)
            work = buffers.get(kind)
            if work is None:  # workspaces, kept for the next product
                work = buffers[kind] = (
                    np.empty((n, 1), kind),
                    np.empty((n, 1), kind),
                    np.empty(solver.work_size(1), kind),
                    np.empty((solver.border.size, 1), kind),
                )
            out = np.empty(2 * n, kind)
            shift_invert_apply(
                solver.packed,
                rows.indptr,
                unsigned_indices,
                rows.data,
                sigma,
                identity,
                scale,
                y,
                out,
                *work,
            )
            return out

    else:
        solve = sla.splu(quadratic.tocsc(), permc_spec=PERMC_SPEC).solve

        def matvec(y):
            y = np.asarray(y).ravel()
            q = -solve(mass @ y[:n] + coupled @ y[n:])
            z = np.concatenate([y[n:] + sigma * q, q])
            return z if identity == 0.0 and scale == 1.0 else identity * y + scale * z

    return _Operator(matvec, 2 * n, dtype)


class _Operator(sla.LinearOperator):
    """The :class:`~scipy.sparse.linalg.LinearOperator` of ``matvec`` (n × n) whose
    ``matvec`` of a vector (n,) calls it directly: ARPACK's reverse communication calls it once
    per Arnoldi step, and the generic checks cost a tenth of a product."""

    def __init__(self, matvec, n: int, dtype):
        super().__init__(dtype, (n, n))
        self._function = matvec

    def _matvec(self, x):
        return self._function(x)

    def matvec(self, x):
        if getattr(x, "shape", None) == self.shape[:1]:
            return self._function(x)
        return super().matvec(x)


def nearest_eigenvalues(
    mass, gyro, stiff, count: int = 10, shift: float = 0.0, *, vectors: bool = False, partition=None
) -> SparseFrozen:
    """The ``count`` eigenvalues of det(λ²M + λG + K) = 0 nearest the real ``shift`` [1/s],
    for sparse M, G, K, sorted by descending real part (``partition``: as
    :func:`rightmost_eigenvalues`)."""
    n = mass.shape[0]
    if not 1 <= count <= 2 * n - 2:
        raise ValueError(f"count = {count}: the sparse solver returns 1 to {2 * n - 2} values")
    op = _shift_invert(mass, gyro, stiff, float(shift), partition)
    v0 = np.random.default_rng(0).standard_normal(2 * n)  # fixed start: reproducible
    try:
        nu, vec = sla.eigs(
            op, k=count, which="LM", v0=v0, tol=1e-14, ncv=min(2 * n, max(2 * count + 1, 40))
        )
    except sla.ArpackNoConvergence:
        raise RuntimeError(f"Arnoldi did not converge about σ = {shift:g}") from None
    lam = shift + 1.0 / nu
    order = np.lexsort((-lam.imag, -lam.real))
    lam, vec = lam[order], vec[:, order]
    radius = float(np.abs(lam - shift).max())
    return SparseFrozen(
        lam, vec / np.linalg.norm(vec, axis=0) if vectors else None, float(shift), radius
    )


#: ARPACK's relative tolerance on μ. An error dμ moves λ = a + 2a/(μ − 1) by 2a dμ/(μ − 1)²;
#: measured against the dense solver (P2, N = 8) the eigenvalues agree to 1e-12 relative.
#: Six more Ritz values than asked for, and ncv = 2k + 10, were the fastest settings measured.
ARPACK_TOL = 1e-10


def _cayley(problem, a: float, k: int, partition=None, vectors: bool = True):
    """(μ, vectors or None) of the k dominant eigenvalues of the Cayley transform of one
    problem."""
    mass, gyro, stiff = problem
    n = mass.shape[0]
    dtype = np.result_type(mass.dtype, gyro.dtype, stiff.dtype, float)
    op = _shift_invert(mass, gyro, stiff, a, partition, identity=1.0, scale=2.0 * a)
    v0 = np.random.default_rng(0).standard_normal(2 * n).astype(dtype)  # reproducible
    k = min(k, 2 * n - 2)
    try:
        out = sla.eigs(
            op,
            k=k,
            which="LM",
            v0=v0,
            tol=ARPACK_TOL,
            ncv=min(2 * n, 2 * k + 10),
            maxiter=20 * n,
            return_eigenvectors=vectors,
        )
    except sla.ArpackNoConvergence as exc:
        if len(exc.eigenvalues) == 0:
            raise RuntimeError(
                f"Arnoldi did not converge (Cayley parameter a = {a:g} 1/s)"
            ) from None
        return exc.eigenvalues, exc.eigenvectors if vectors else None
    return out if vectors else (out, None)


def rightmost_eigenvalues(
    problems,
    count: int = 10,
    *,
    scale: float,
    vectors: bool = False,
    multiplicity=None,
    max_passes: int = 6,
    partitions=None,
) -> list[SparseFrozen]:
    """The ``count`` eigenvalues of det(λ²M + λG + K) = 0 that dominate the Cayley transform
    (module docstring: every unstable eigenvalue first), over one or more independent
    problems ``problems`` = [(M, G, K), …] (the symmetry classes of one model, or one problem),
    all with the same Cayley parameter. Returns one :class:`SparseFrozen` per problem with its
    share of the ``count`` (sorted by descending real part). ``scale`` [1/s] is the first
    parameter a₀; ``shift`` of the results is the final a, ``radius`` the smallest |μ|
    kept overall (every eigenvalue with a larger |μ| is among them). ``multiplicity[j]`` is
    how many times problem j's eigenvalues occur in the whole spectrum (2 for a Fourier class
    that stands for its complex-conjugate class too); the count is shared accordingly.
    ``partitions[j]`` (border, blocks) of problem j's arrow structure, or None, selects the
    bordered solver (:class:`sailsim.linalg.BorderedSolver`) for its shift-invert; without it
    one SuperLU of the whole quadratic is used."""
    multiplicity = [1] * len(problems) if multiplicity is None else list(multiplicity)
    partitions = [None] * len(problems) if partitions is None else list(partitions)
    total = sum(2 * p[0].shape[0] - 2 for p in problems)
    if not 1 <= count <= total:
        raise ValueError(f"count = {count}: the sparse solver returns 1 to {total} values")
    if not (np.isfinite(scale) and scale > 0):
        raise ValueError(f"Cayley parameter a = {scale!r} must be a finite number > 0")
    a = float(scale)
    for _ in range(max_passes):
        parts = [
            _cayley(p, a, count + 6, part, vectors)
            for p, part in zip(problems, partitions, strict=True)
        ]
        lams = [a + 2.0 * a / (mu - 1.0) for mu, _ in parts]  # μ = (λ + a)/(λ − a)
        top = max(float(lam.real.max()) for lam in lams)
        if top <= 0.5 * a:
            break
        a = 4.0 * top
    moduli = np.concatenate(
        [np.repeat(np.abs(mu), r) for (mu, _), r in zip(parts, multiplicity, strict=True)]
    )
    cut = np.sort(moduli)[::-1][min(count, moduli.size) - 1]
    out = []
    for (mu, vec), lam in zip(parts, lams, strict=True):
        keep = np.flatnonzero(np.abs(mu) >= cut)
        lam = lam[keep]
        rank = np.lexsort((-lam.imag, -lam.real))
        lam = lam[rank]
        if vectors:
            vec = vec[:, keep[rank]]
            vec = vec / np.linalg.norm(vec, axis=0)
        out.append(SparseFrozen(lam, vec if vectors else None, a, float(cut)))
    return out


def cyclic_blocks(matrices, permutation: np.ndarray, sectors: int, rtol: float):
    """Fourier blocks Q_k = Σ_d ω^{kd} C_d (ω = e^{2πi/N}, k = 0 … N/2) of sparse matrices
    that are block circulant in the sector ordering ``permutation`` (theory §11), with
    A[s, t] = C_{(t − s) mod N}; None unless every block agrees with its circulant copy to
    ``rtol`` of the matrix's largest entry. x_s = ω^{ks} u / √N maps a class-k vector u back."""
    import scipy.sparse as sp

    m = permutation.size // sectors
    omega = np.exp(2j * np.pi / sectors)
    out: list[list[Any]] = [[] for _ in range(sectors // 2 + 1)]
    for matrix in matrices:
        a = sp.csr_matrix(matrix)[permutation][:, permutation].tocsr()
        scale = abs(a).max() if a.nnz else 1.0
        blocks = [a[:m, d * m : (d + 1) * m] for d in range(sectors)]
        for s in range(1, sectors):
            for t in range(sectors):
                diff = a[s * m : (s + 1) * m, t * m : (t + 1) * m] - blocks[(t - s) % sectors]
                if diff.nnz and abs(diff).max() > rtol * scale:
                    return None
        for k in range(sectors // 2 + 1):
            q = sum(omega ** (k * d) * blocks[d] for d in range(sectors))
            out[k].append((q.real if 2 * k % sectors == 0 else q).tocsr())
    return [tuple(x) for x in out]
