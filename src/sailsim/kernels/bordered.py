"""The solve of a bordered (arrow) linear system on plain arrays (theory §6, §8.2).

With the unknowns split into a border B and blocks 1 … nₖ that couple to each other only
through B,

    [ A₁             C₁ ] [x₁]   [b₁]
    [     ⋱          ⋮  ] [⋮ ] = [⋮ ]
    [         Aₙ     Cₙ ] [xₙ]   [bₙ]
    [ R₁  …   Rₙ    A_BB] [x_B]  [b_B]

the solve is an exact block elimination: yᵢ = Aᵢ⁻¹ bᵢ, the Schur system
(A_BB − Σ Rᵢ Aᵢ⁻¹ Cᵢ) x_B = b_B − Σ Rᵢ yᵢ, and xᵢ = yᵢ − Xᵢ x_B with Xᵢ = Aᵢ⁻¹ Cᵢ. The
sparse LU factors of the blocks (Pr Aᵢ Pc = L U, SuperLU's convention), the dense Xᵢ and the
LU of the Schur complement are prepared by :class:`sailsim.linalg.BorderedSolver`; this
module only runs the triangular solves and the closure. Blocks that share one factor (equal
matrices) are solved together, their right-hand sides side by side in one workspace, so that
every factor entry is loaded once for all of them.

The packed factor is one tuple of arrays (see :func:`bordered_solve`); the right-hand sides
are the columns of a row-major (n, k) array, real or complex.
"""

from __future__ import annotations

import numpy as np

from .jit import jit


@jit(inline="always")
def _row4(W, i, first, last, idx, val, scale):
    """W[i, :4] = scale · (W[i, :4] − Σ_p val[p] W[idx[p], :4]), p in first … last − 1. With
    unsigned pointers and indices (``linalg.bordered._INDEX``) numba drops its negative-index
    guards and LLVM makes the four columns one vector operation."""
    a0, a1, a2, a3 = W[i, 0], W[i, 1], W[i, 2], W[i, 3]
    for p in range(first, last):
        f, j = val[p], idx[p]
        a0 -= f * W[j, 0]
        a1 -= f * W[j, 1]
        a2 -= f * W[j, 2]
        a3 -= f * W[j, 3]
    W[i, 0] = a0 * scale
    W[i, 1] = a1 * scale
    W[i, 2] = a2 * scale
    W[i, 3] = a3 * scale


@jit
def _triangular_solves(W, start, pstart, l_ptr, l_idx, l_val, u_ptr, u_idx, u_val, u_dinv):
    """Overwrite the (n, c) workspace ``W`` with U⁻¹ L⁻¹ W: L unit lower and U upper, their
    off-diagonal parts by rows (CSR, row pointers from ``pstart``, the diagonal inverse of U from
    ``start``). Rows are accumulated in registers; one and four columns (one block, or the four
    quadrants of the symmetric sail) have their own loops (:func:`_row4`)."""
    n, c = W.shape
    if c == 1:
        for i in range(n):
            acc = W[i, 0]
            for p in range(l_ptr[pstart + i], l_ptr[pstart + i + 1]):
                acc -= l_val[p] * W[l_idx[p], 0]
            W[i, 0] = acc
        for i in range(n - 1, -1, -1):
            acc = W[i, 0]
            for p in range(u_ptr[pstart + i], u_ptr[pstart + i + 1]):
                acc -= u_val[p] * W[u_idx[p], 0]
            W[i, 0] = acc * u_dinv[start + i]
    elif c == 4:
        for i in range(n):
            _row4(W, i, l_ptr[pstart + i], l_ptr[pstart + i + 1], l_idx, l_val, 1.0)
        for i in range(n - 1, -1, -1):
            _row4(W, i, u_ptr[pstart + i], u_ptr[pstart + i + 1], u_idx, u_val, u_dinv[start + i])
    else:
        for i in range(n):
            for p in range(l_ptr[pstart + i], l_ptr[pstart + i + 1]):
                f = l_val[p]
                j = l_idx[p]
                for m in range(c):
                    W[i, m] -= f * W[j, m]
        for i in range(n - 1, -1, -1):
            for p in range(u_ptr[pstart + i], u_ptr[pstart + i + 1]):
                f = u_val[p]
                j = u_idx[p]
                for m in range(c):
                    W[i, m] -= f * W[j, m]
            d = u_dinv[start + i]
            for m in range(c):
                W[i, m] *= d


@jit
def dense_lu(a, piv):
    """LU with partial pivoting of the square ``a`` in place, as LAPACK's getrf (row k swapped
    with piv[k], 0-based, in order; unit lower L below the diagonal, U on and above it), for
    ``_dense_lu_solve``. Returns True if a pivot is exactly zero (singular)."""
    n = a.shape[0]
    singular = False
    for k in range(n):
        p, big = k, abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > big:
                p, big = i, abs(a[i, k])
        piv[k] = p
        if p != k:
            for j in range(n):
                t = a[k, j]
                a[k, j] = a[p, j]
                a[p, j] = t
        d = a[k, k]
        if d == 0.0:
            singular = True
            continue
        for i in range(k + 1, n):
            f = a[i, k] / d
            a[i, k] = f
            for j in range(k + 1, n):
                a[i, j] -= f * a[k, j]
    return singular


@jit
def _dense_lu_solve(lu, piv, B):
    """Solve A X = B in place for the row-major (n, k) ``B``, with ``lu, piv`` the LAPACK
    getrf factors of A (row i swapped with piv[i], 0-based, in order)."""
    n, k = B.shape
    for i in range(n):
        p = piv[i]
        if p != i:
            for j in range(k):
                t = B[i, j]
                B[i, j] = B[p, j]
                B[p, j] = t
    for i in range(n):
        for r in range(i):
            f = lu[i, r]
            for j in range(k):
                B[i, j] -= f * B[r, j]
    for i in range(n - 1, -1, -1):
        for r in range(i + 1, n):
            f = lu[i, r]
            for j in range(k):
                B[i, j] -= f * B[r, j]
        d = 1.0 / lu[i, i]
        for j in range(k):
            B[i, j] *= d


@jit
def bordered_solve(packed, rhs, out, work, border_rhs):
    """out = A⁻¹ rhs for the bordered matrix A whose factors are ``packed`` (module docstring).

    ``rhs``, ``out``: (n, k) row-major, ``out`` of the result dtype and not aliasing ``rhs``;
    ``work``: flat, of the result dtype, at least (Σ over blocks of their sizes) × k entries;
    ``border_rhs``: (n_border, k) of the result dtype.

    ``packed`` = (border, schur_lu, schur_piv, lu_row, l_ptr, l_idx, l_val, u_ptr, u_idx,
    u_val, u_dinv, slot_ptr, gather, scatter, r_ptr, r_rows, r_val_ptr, r_val, r_map, x_ptr,
    x_cols, x_val_ptr, x_val, x_map), by group g of m_g equal blocks of size n_g sharing one
    factor:

    * the factor, rows lu_row[g] … lu_row[g + 1] of u_dinv (the inverse diagonal of U), its
      row pointers from lu_row[g] + g in l_ptr and u_ptr (CSR without the diagonal);
    * the workspace W (n_g, m_g) of the group's right-hand sides side by side: W[i, s] =
      rhs[gather[o + i m_g + s]] and out[scatter[o + i m_g + s]] = W[i, s], o = slot_ptr[g];
    * the border rows that block s couples to, r_rows[r_ptr[g]:r_ptr[g + 1]] as (m_g, n_r)
      (−1 where a block has fewer), with those rows of Rᵢ among the rows of r_val (·, n_g)
      from r_val_ptr[g], row r_map[r_ptr[g] + s n_r + t] for block s's t-th border row; the
      border columns it couples to, x_cols (m_g, n_x) from x_ptr[g] (padded with zeros), with
      those columns of Xᵢ = Aᵢ⁻¹ Cᵢ among the rows of x_val (·, n_g) from x_val_ptr[g], row
      x_map[x_ptr[g] + s n_x + t]. :class:`sailsim.linalg.BorderedSolver` stores every block's
      own rows (the maps count up); blocks with equal values may share rows (the Newmark
      loop's four quadrants).
      Both run along W's rows (the factor's order), block by block and row by row of the
      border, so that each acts on a block's solution as a contiguous dot product or update
      (vectorised; the row-major (n_g, m_g, n_r) layout was 3× slower).
    """
    (
        border,
        schur_lu,
        schur_piv,
        lu_row,
        l_ptr,
        l_idx,
        l_val,
        u_ptr,
        u_idx,
        u_val,
        u_dinv,
        slot_ptr,
        gather,
        scatter,
        r_ptr,
        r_rows,
        r_val_ptr,
        r_val,
        r_map,
        x_ptr,
        x_cols,
        x_val_ptr,
        x_val,
        x_map,
    ) = packed
    k = rhs.shape[1]
    nb = border.shape[0]
    groups = lu_row.shape[0] - 1
    for r in range(nb):
        for j in range(k):
            border_rhs[r, j] = rhs[border[r], j]
    # 1. y = A_i⁻¹ b_i for every block, side by side per group; b_B − Σ R_i y_i
    for g in range(groups):
        n = lu_row[g + 1] - lu_row[g]
        o = slot_ptr[g]
        m = (slot_ptr[g + 1] - o) // n if n else 0
        if m == 0:
            continue
        W = work[o * k : (o + n * m) * k].reshape((n, m * k))
        for i in range(n):
            for s in range(m):
                src = gather[o + i * m + s]
                for j in range(k):
                    W[i, s * k + j] = rhs[src, j]
        _triangular_solves(
            W, lu_row[g], lu_row[g] + g, l_ptr, l_idx, l_val, u_ptr, u_idx, u_val, u_dinv
        )
        n_r = (r_ptr[g + 1] - r_ptr[g]) // m
        if n_r:
            rows = r_rows[r_ptr[g] : r_ptr[g + 1]]
            row_of = r_map[r_ptr[g] : r_ptr[g + 1]]
            vals = r_val[r_val_ptr[g] : r_val_ptr[g + 1]]
            vals = vals.reshape((vals.shape[0] // n, n))
            col = np.empty(n, dtype=W.dtype)
            for j in range(k):
                for s in range(m):  # one block's solution as a contiguous vector, then dots
                    for i in range(n):
                        col[i] = W[i, s * k + j]
                    for t in range(n_r):
                        row = rows[s * n_r + t]
                        if row < 0:
                            continue
                        v = vals[row_of[s * n_r + t]]
                        acc = col[0] * 0.0
                        for i in range(n):
                            acc += v[i] * col[i]
                        border_rhs[row, j] -= acc
    # 2. the Schur system on the border
    if nb:
        _dense_lu_solve(schur_lu, schur_piv, border_rhs)
    # 3. x_i = y_i − X_i x_B, back to system order
    for g in range(groups):
        n = lu_row[g + 1] - lu_row[g]
        o = slot_ptr[g]
        m = (slot_ptr[g + 1] - o) // n if n else 0
        if m == 0:
            continue
        W = work[o * k : (o + n * m) * k].reshape((n, m * k))
        n_x = (x_ptr[g + 1] - x_ptr[g]) // m
        if nb and n_x:
            cols = x_cols[x_ptr[g] : x_ptr[g + 1]]
            row_of = x_map[x_ptr[g] : x_ptr[g + 1]]
            vals = x_val[x_val_ptr[g] : x_val_ptr[g + 1]]
            vals = vals.reshape((vals.shape[0] // n, n))
            col = np.empty(n, dtype=W.dtype)
            for j in range(k):
                for s in range(m):  # one block's column, less its X columns times x_B
                    for i in range(n):
                        col[i] = W[i, s * k + j]
                    for t in range(n_x):
                        xb = border_rhs[cols[s * n_x + t], j]
                        v = vals[row_of[s * n_x + t]]
                        for i in range(n):
                            col[i] -= v[i] * xb
                    for i in range(n):
                        W[i, s * k + j] = col[i]
        for i in range(n):
            for s in range(m):
                dst = scatter[o + i * m + s]
                for j in range(k):
                    out[dst, j] = W[i, s * k + j]
    for r in range(nb):
        for j in range(k):
            out[border[r], j] = border_rhs[r, j]


@jit
def shift_invert_apply(
    packed, b_ptr, b_idx, b_val, sigma, identity, scale, y, out, rhs, q, work, border_rhs
):
    """out = identity · y + scale · (A − σ)⁻¹ y for the first-order operator A of
    λ²M + λG + K on y = [y₁; y₂] (n each; :mod:`sailsim.linalg.shift_invert`), in one call:

        rhs = M y₁ + (G + σM) y₂ = B y,   q = −P(σ)⁻¹ rhs,   (A − σ)⁻¹ y = [y₂ + σq; q],

    with B = [M, G + σM] as CSR (``b_ptr``, ``b_idx``, ``b_val``; n × 2n) and P(σ) factored
    in ``packed`` (:func:`bordered_solve`). ``rhs``, ``q``: (n, 1) of the result dtype;
    ``work``, ``border_rhs``: as :func:`bordered_solve` for one column."""
    n = rhs.shape[0]
    for i in range(n):
        rhs[i, 0] = 0.0
        a0 = a1 = a2 = a3 = rhs[i, 0]  # four sums, so that the products do not wait on one
        p, last = b_ptr[i], b_ptr[i + 1]
        while p + 3 < last:
            a0 += b_val[p] * y[b_idx[p]]
            a1 += b_val[p + 1] * y[b_idx[p + 1]]
            a2 += b_val[p + 2] * y[b_idx[p + 2]]
            a3 += b_val[p + 3] * y[b_idx[p + 3]]
            p += 4
        while p < last:
            a0 += b_val[p] * y[b_idx[p]]
            p += 1
        rhs[i, 0] = (a0 + a1) + (a2 + a3)
    bordered_solve(packed, rhs, q, work, border_rhs)
    for i in range(n):
        qi = -q[i, 0]
        out[i] = identity * y[i] + scale * (y[n + i] + sigma * qi)
        out[n + i] = identity * y[n + i] + scale * qi
