"""The sparse frozen solve (``method="sparse"``, theory §8.3): the rightmost eigenvalues of a
large finite-element model by Arnoldi on a Cayley transform of the sparse problem. The solver
is :mod:`sailsim.linalg.shift_invert`; this module assembles its problems, one per cyclic-symmetry
class (theory §11) where the layout has the symmetry, and expands the class vectors back to
system coordinates. At L̇ = 0 the problem is conservative and the lowest modes give λ = ±iω
exactly (theory §8.1). :func:`sailsim.stability.frozen_eigenvalues` dispatches here and wraps
the result."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..model.cache import PerConstants
from ..model.layout import arrow_partition
from ..model.symmetry import CIRCULANT_RTOL, sail_cyclic_symmetry
from .blocks import NO_CLASS, _unit_columns, descending_real_order

if TYPE_CHECKING:
    from ..model.system import SailModel

#: How many rightmost eigenvalues the sparse solver returns by default.
SPARSE_COUNT = 10


def _sparse_solve(fm, length, rate, count, vectors) -> tuple:
    """(λ, right vectors on [q̇; q] or None, classes) of the frozen model ``fm`` at
    (``length``, ``rate``): ``count`` eigenvalues by descending real part."""
    import scipy.sparse as sp

    from ..modal import sparse_lowest_modes

    if vectors == "both":
        raise ValueError("method 'sparse' computes right eigenvectors only")

    def matrices():
        return tuple(sp.csr_matrix(x) for x in fm.matrices(length, rate, 0.0))

    if rate == 0.0:  # conservative: λ = ±iω exactly (theory §8.1)
        M, _, K = matrices()
        half = (count + 1) // 2
        omega2, shapes = sparse_lowest_modes(K, M, half, arrow_partition(fm.dofs))
        omega = np.sqrt(np.clip(omega2, 0.0, None))
        lam = np.concatenate([1j * omega, -1j * omega])
        order = descending_real_order(lam)[:count]
        right = None
        if vectors == "right":
            right = _unit_columns(
                np.vstack([lam * np.hstack([shapes, shapes]), np.hstack([shapes, shapes])]).astype(
                    complex
                )
            )
            right = right[:, order]
        lam = lam[order]
        classes = np.full(lam.size, NO_CLASS)
    else:
        basis = fm.constants.integrals.membrane_basis
        refinement = basis.order * basis.divisions if fm.constants.sparse else 1
        scale = 4.0 * abs(rate) / float(length) * refinement
        lam, right, classes = _sparse_rightmost(
            fm, matrices, (length, rate), count, scale, vectors == "right"
        )
    return lam, right, classes


_SPARSE_BLOCKS = PerConstants(8)


def _sparse_cyclic(model: SailModel):
    """(symmetry, per solved class k: (pattern, Fourier blocks of the constants, of the
    gyroscopic constants)) of a sparse model, or None without the symmetry; cached per
    constants. Each class's blocks lie on one CSR ``pattern`` (indptr, indices), the union of
    theirs, as the rows of a dense (9, nnz) array, so that a class matrix at given
    coefficients is one product of its coefficients with that array, and every class matrix
    (and P(σ) of the shift-invert) has the same pattern (the bordered solver's layout of it is
    reused)."""
    from ..linalg.shift_invert import cyclic_blocks

    def build():
        symmetry = sail_cyclic_symmetry(model.layout, model.boom_modes, model.membrane_modes)
        if symmetry is None:
            return None
        args = (symmetry.permutation, symmetry.sectors, CIRCULANT_RTOL)
        stack = cyclic_blocks(model.constants.stack, *args)
        gyro = cyclic_blocks(model.gyroscopic_constants(), *args)
        if stack is None or gyro is None:
            return None
        return symmetry, [_on_one_pattern(s, g) for s, g in zip(stack, gyro, strict=True)]

    return _SPARSE_BLOCKS.get(model.constants, build)


def _on_one_pattern(stack, gyro) -> tuple:
    """((indptr, indices), stack data (len(stack), nnz), gyro data (len(gyro), nnz)) of two
    lists of CSR matrices of one shape, on the union of their patterns."""
    from ..linalg.pattern import on_one_pattern

    pattern, (stack_data, gyro_data) = on_one_pattern(stack, gyro)
    return (pattern.indptr, pattern.indices), stack_data, gyro_data


def _class_matrices(pattern, data, coefficients):
    """The CSR matrix Σ cᵢ Uᵢ of blocks on one pattern (:func:`_on_one_pattern`)."""
    import scipy.sparse as sp

    indptr, indices = pattern
    n = indptr.size - 1
    values = np.asarray(coefficients, dtype=float) @ data
    return sp.csr_matrix((values, indices, indptr), shape=(n, n))


def _sparse_rightmost(fm, matrices, point, count, scale, vectors):
    """Sparse Cayley–Arnoldi rightmost eigenvalues, per cyclic-symmetry class where the model
    has the symmetry (classes 0 … N/2 solved, N − k as conjugates), else on the whole model
    (``matrices()``: its sparse (M, G, K), only assembled there).
    Returns (λ, right vectors on [q̇; q] or None, classes), by descending real part."""
    from ..linalg.shift_invert import rightmost_eigenvalues

    cyclic = _sparse_cyclic(fm)
    if cyclic is None:
        (res,) = rightmost_eigenvalues(
            [matrices()], count, scale=scale, vectors=vectors, partitions=[arrow_partition(fm.dofs)]
        )
        order = descending_real_order(res.eigenvalues)
        return (
            res.eigenvalues[order],
            None if res.right is None else res.right[:, order],
            np.full(order.size, NO_CLASS),
        )
    symmetry, blocks = cyclic
    c_m, c_g, c_k = fm.coefficients(*point, 0.0)
    problems = [
        (
            _class_matrices(pattern, stack, c_m),
            _class_matrices(pattern, gyro, c_g),
            _class_matrices(pattern, stack, c_k),
        )
        for pattern, stack, gyro in blocks
    ]
    order_n = symmetry.sectors
    conj = [k for k in range(len(blocks)) if 0 < k and 2 * k != order_n]
    mult = [2 if k in conj else 1 for k in range(len(blocks))]
    # each class matrix is an arrow too: the boom's n_B coordinates and one membrane block
    arrows = [symmetry.class_partition()] * len(problems)
    parts = rightmost_eigenvalues(
        problems, count, scale=scale, vectors=vectors, multiplicity=mult, partitions=arrows
    )
    lams, vecs, classes = [], [], []
    for k, res in enumerate(parts):
        pieces = [(k, res.eigenvalues, res.right)]
        if k in conj:
            pieces.append(
                (
                    order_n - k,
                    res.eigenvalues.conj(),
                    None if res.right is None else res.right.conj(),
                )
            )
        for cls, lam, right in pieces:
            lams.append(lam)
            classes.append(np.full(lam.size, cls))
            if vectors:
                vecs.append(_expand_class(symmetry, cls, right))
    lam, classes = np.concatenate(lams), np.concatenate(classes)
    order = descending_real_order(lam, classes)[:count]
    right = _unit_columns(np.hstack(vecs)[:, order]) if vectors else None
    return lam[order], right, classes[order]


def _expand_class(symmetry, k: int, vectors: np.ndarray) -> np.ndarray:
    """Class-k vectors on [u̇; u] (2m, j) → system vectors on [q̇; q]: x_s = ω^{ks} u / √N."""
    n, m = symmetry.size, symmetry.sector_size
    phase = np.exp(2j * np.pi * k * np.arange(symmetry.sectors) / symmetry.sectors)
    out = np.empty((2 * n, vectors.shape[1]), dtype=complex)
    inv = symmetry.inverse_permutation
    for half in (0, 1):
        u = vectors[half * m : (half + 1) * m]  # (m, j)
        sectors = phase[:, None, None] * u[None] / np.sqrt(symmetry.sectors)  # (N, m, j)
        out[half * n : (half + 1) * n] = sectors.reshape(n, -1)[inv]
    return out
