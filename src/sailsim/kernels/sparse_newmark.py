"""The Newmark step loop of a large finite-element model on plain arrays (theory §6, §8.2).

Each step solves S a = f, S = M + γΔt G + βΔt² K at t_{n+1}, f = −(G q̇* + K q*), where every
matrix is a combination of constant matrices with per-step coefficients. The products are
formed from the lifting of theory §6: the constants restricted to one quadrant's local
coordinates [p_first, p_second, q] (the same numbers for every quadrant; entries between two
boom coordinates excluded) and a dense boom–boom part, so that one pass over the local pattern
serves all quadrants at once.

The solve is GCR, the minimal-residual iteration a = Σ θ_j d_j over S-orthonormalised
directions d_j: first the last ``history`` accelerations (no solve needed), then
d = P⁻¹ r, P the bordered matrix with the quadrant factor of S at an earlier step scaled by α
and this step's exact border (:func:`sailsim.kernels.bordered.bordered_solve` on a packed
factor whose border arrays are refreshed every step; S changes by O(Δt) per step), until
‖f − S a‖ ≤ ``rtol`` ‖f‖. When ``max_sweeps`` solves do not reach that, the loop stops before
the step and asks for a new reference (status STALE); the first step after a new factorization
(``fresh``) is accepted as it is.
"""

from __future__ import annotations

import numpy as np

from . import bordered
from .jit import jit

OK, NON_FINITE, STALE = 0, 1, 3


@jit
def _gather(x, loc, xl):
    """xl[i, s] = x[loc[s, i]]: the local vectors of every quadrant side by side."""
    for s in range(loc.shape[0]):
        for i in range(loc.shape[1]):
            xl[i, s] = x[loc[s, i]]


@jit
def _local_product(lp_ptr, lp_idx, val, xl, loc, y):
    """y += Σ_s P_s A xl_s over the quadrants s: A the local matrix of values ``val`` on the
    pattern (lp_ptr, lp_idx), xl the local vectors side by side (:func:`_gather`)."""
    quads, nl = loc.shape[0], loc.shape[1]
    if quads == 4:
        # with unsigned lp_ptr and lp_idx numba drops its negative-index guards and LLVM turns
        # the four quadrants into one vector operation (2.3× faster than with int64 indices)
        for i in range(nl):
            a0 = a1 = a2 = a3 = 0.0
            for p in range(lp_ptr[i], lp_ptr[i + 1]):
                f, j = val[p], lp_idx[p]
                a0 += f * xl[j, 0]
                a1 += f * xl[j, 1]
                a2 += f * xl[j, 2]
                a3 += f * xl[j, 3]
            y[loc[0, i]] += a0
            y[loc[1, i]] += a1
            y[loc[2, i]] += a2
            y[loc[3, i]] += a3
    else:
        for i in range(nl):
            for s in range(quads):
                acc = 0.0
                for p in range(lp_ptr[i], lp_ptr[i + 1]):
                    acc += val[p] * xl[lp_idx[p], s]
                y[loc[s, i]] += acc


@jit
def _border_product(border, mat, x, y):
    """y[border] += mat x[border] (dense boom–boom part)."""
    nb = border.shape[0]
    for r in range(nb):
        acc = 0.0
        for c in range(nb):
            acc += mat[r, c] * x[border[c]]
        y[border[r]] += acc


@jit
def _dot(x, y):
    s = 0.0
    for i in range(x.shape[0]):
        s += x[i] * y[i]
    return s


@jit
def _s_product(lp_ptr, lp_idx, s_val, loc, border, s_bb, d, w, xl):
    """w = S d from the local and boom–boom values of S."""
    w[:] = 0.0
    _gather(d, loc, xl)
    _local_product(lp_ptr, lp_idx, s_val, xl, loc, w)
    _border_product(border, s_bb, d, w)


@jit
def _gcr_update(dirs, images, j, x, r):
    """Make direction j and its image S d_j orthonormal (in the image) to the earlier ones,
    then x += θ d_j, r −= θ S d_j with θ minimising ‖r‖. Returns 0 for a direction that
    adds nothing (zero image), else 1."""
    d, w = dirs[j], images[j]
    n = d.shape[0]
    for i in range(j):  # modified Gram–Schmidt
        c = _dot(images[i], w)
        for k in range(n):
            w[k] -= c * images[i, k]
            d[k] -= c * dirs[i, k]
    norm = np.sqrt(_dot(w, w))
    if not norm > 0.0:
        return 0
    theta = _dot(w, r) / norm
    for k in range(n):
        w[k] /= norm
        d[k] /= norm
        x[k] += theta * d[k]
        r[k] -= theta * w[k]
    return 1


@jit
def newmark_bordered(
    packed,
    lp_ptr,
    lp_idx,
    lp_val,
    local,
    loc,
    border,
    bb_val,
    coef_m,
    coef_g,
    coef_k,
    dt,
    beta,
    gamma,
    q,
    v,
    a,
    a_prev,
    step0,
    out_every,
    out_q,
    out_v,
    fresh,
    rtol,
    max_sweeps,
    history,
    r_parts,
    r_map,
    x_parts,
    x_map,
    z_parts,
    s_ref,
    gram,
):
    """Advance ``q, v, a`` (in place) over the steps of the coefficient rows; save every
    ``out_every``-th state into ``out_q, out_v``.

    Arrays: ``coef_m, coef_g, coef_k`` (steps, n_c) the weights of the n_c constants in M, G, K;
    ``bb_val`` (n_c, n_border, n_border) their boom–boom parts at the system indices ``border``;
    ``lp_val`` (n_l, nnz) the local values of the constants ``local`` (n_l indices into the n_c)
    on the local pattern (lp_ptr, lp_idx) of ñ rows; ``loc`` (quadrants, ñ) the system index of
    every local coordinate; ``packed`` the bordered factor of the reference S. Step ``step``
    of the rows is step ``step0 + step`` of the output count. Returns (steps done, status,
    sweeps): status OK, NON_FINITE (the next state would not be finite) or STALE (the reference
    is too far from S at the next step: refactor there and call again with ``fresh``).

    The preconditioner of a step is the reference's block factors scaled by α (the
    least-squares fit of the step's block values to the reference's, from ``gram`` (n_l, n_l),
    the Frobenius products of the constants' membrane parts, and ``s_ref`` (n_l), the
    reference's weights of the local constants) with the step's exact border: rows
    Σ s_k ``r_parts[k]``, columns Σ (s_k/α) ``x_parts[k]`` (the rows of the packed r_val and
    x_val, shared by the blocks through ``r_map``, ``x_map``: the quadrants that share one
    factor have equal values, in another border order) and Schur complement
    S_BB − Σ s_k s_l ``z_parts[k, l]`` / α (:meth:`sailsim.linalg.BorderedSolver.border_terms`),
    factored anew at every step (n_border² entries)."""
    n = q.shape[0]
    quads, nl = loc.shape[0], loc.shape[1]
    n_l, nnz = lp_val.shape[0], lp_val.shape[1]
    n_c = bb_val.shape[0]
    nb = border.shape[0]
    bdt2 = beta * dt * dt
    gdt = gamma * dt
    s_val = np.empty(nnz)
    g_val = np.empty(nnz)
    k_val = np.empty(nnz)
    s_bb = np.empty((nb, nb))
    g_bb = np.empty((nb, nb))
    k_bb = np.empty((nb, nb))
    xl_a = np.empty((nl, quads))
    xl_b = np.empty((nl, quads))
    q_star = np.empty(n)
    v_star = np.empty(n)
    r = np.empty(n)
    x = np.empty(n)
    dirs = np.empty((max_sweeps + history, n))
    images = np.empty((max_sweeps + history, n))
    work = np.empty(n)
    border_rhs = np.empty((nb, 1))
    rhs = np.empty(n)
    s_loc = np.empty(n_l)
    r_0 = np.empty(r_parts.shape[1])
    x_0 = np.empty(x_parts.shape[1])
    r_ptr = np.array([0, r_0.shape[0]], dtype=np.int64)
    x_ptr = np.array([0, x_0.shape[0]], dtype=np.int64)
    schur_t = np.empty((nb, nb))
    piv_t = np.empty(nb, dtype=np.int64)
    pk = (
        packed[:1]
        + (schur_t, piv_t)
        + packed[3:16]
        + (r_ptr, r_0, r_map)
        + packed[19:21]
        + (x_ptr, x_0, x_map)
    )
    den = 0.0
    for c in range(n_l):
        for e in range(n_l):
            den += gram[c, e] * s_ref[c] * s_ref[e]
    saved = 0
    sweeps = 0
    for step in range(coef_m.shape[0]):
        cm, cg, ck = coef_m[step, local], coef_g[step, local], coef_k[step, local]
        bm, bg, bk = coef_m[step], coef_g[step], coef_k[step]
        # the local and boom–boom values of G, K and S at t_{n+1}
        for c in range(n_l):
            s_loc[c] = cm[c] + gdt * cg[c] + bdt2 * ck[c]
        g_val[:] = 0.0
        k_val[:] = 0.0
        s_val[:] = 0.0
        for c in range(n_l):  # each constant is in G or K or both (or M alone): skip zeros
            wg, wk, ws = cg[c], ck[c], s_loc[c]
            u = lp_val[c]
            if wg != 0.0 and wk != 0.0:
                for p in range(nnz):
                    f = u[p]
                    g_val[p] += wg * f
                    k_val[p] += wk * f
                    s_val[p] += ws * f
            elif wg != 0.0:
                for p in range(nnz):
                    f = u[p]
                    g_val[p] += wg * f
                    s_val[p] += ws * f
            elif wk != 0.0:
                for p in range(nnz):
                    f = u[p]
                    k_val[p] += wk * f
                    s_val[p] += ws * f
            elif ws != 0.0:
                for p in range(nnz):
                    s_val[p] += ws * u[p]
        for i in range(nb):
            for j in range(nb):
                gs = 0.0
                ks = 0.0
                ms = 0.0
                for c in range(n_c):
                    u = bb_val[c, i, j]
                    gs += bg[c] * u
                    ks += bk[c] * u
                    ms += bm[c] * u
                g_bb[i, j] = gs
                k_bb[i, j] = ks
                s_bb[i, j] = ms + gdt * gs + bdt2 * ks
        # the preconditioner: the reference's blocks scaled by α, this step's border
        num = 0.0
        for c in range(n_l):
            for e in range(n_l):
                num += gram[c, e] * s_loc[c] * s_ref[e]
        alpha = num / den if den > 0.0 else 1.0
        r_0[:] = 0.0
        x_0[:] = 0.0
        for c in range(n_l):
            wr, wx = s_loc[c], s_loc[c] / alpha
            if wr != 0.0:
                rp, xp = r_parts[c], x_parts[c]
                for p in range(r_0.shape[0]):
                    r_0[p] += wr * rp[p]
                for p in range(x_0.shape[0]):
                    x_0[p] += wx * xp[p]
        schur_t[:] = s_bb
        for c in range(n_l):
            for e in range(n_l):
                f = s_loc[c] * s_loc[e] / alpha
                if f != 0.0:
                    for i in range(nb):
                        for j in range(nb):
                            schur_t[i, j] -= f * z_parts[c, e, i, j]
        singular = bordered.dense_lu(schur_t, piv_t)
        c_q = dt * dt * (0.5 - beta)
        c_v = dt * (1.0 - gamma)
        for i in range(n):
            q_star[i] = q[i] + dt * v[i] + c_q * a[i]
            v_star[i] = v[i] + c_v * a[i]
        # r = f = −(G q̇* + K q*)
        r[:] = 0.0
        _gather(v_star, loc, xl_a)
        _gather(q_star, loc, xl_b)
        _local_product(lp_ptr, lp_idx, g_val, xl_a, loc, r)
        _local_product(lp_ptr, lp_idx, k_val, xl_b, loc, r)
        _border_product(border, g_bb, v_star, r)
        _border_product(border, k_bb, q_star, r)
        for i in range(n):
            r[i] = -r[i]
        tol = rtol * np.sqrt(_dot(r, r))
        x[:] = 0.0
        done = 0
        for h in range(history):  # the last accelerations: directions that need no solve
            d = dirs[done]
            d[:] = a if h == 0 else a_prev[h - 1]
            w = images[done]
            _s_product(lp_ptr, lp_idx, s_val, loc, border, s_bb, d, w, xl_a)
            done += _gcr_update(dirs, images, done, x, r)
        converged = np.sqrt(_dot(r, r)) <= tol
        solves = 0
        while not converged and solves < max_sweeps and not singular:
            d = dirs[done]
            for i in range(n):  # the blocks' right-hand sides over α
                rhs[i] = r[i] / alpha
            for i in range(nb):
                rhs[border[i]] = r[border[i]]
            bordered.bordered_solve(pk, rhs.reshape((n, 1)), d.reshape((n, 1)), work, border_rhs)
            _s_product(lp_ptr, lp_idx, s_val, loc, border, s_bb, d, images[done], xl_a)
            if not _gcr_update(dirs, images, done, x, r):
                break
            done += 1
            solves += 1
            converged = np.sqrt(_dot(r, r)) <= tol
        sweeps += solves
        # a fresh reference's own step is exact, unless its refreshed Schur LU is singular
        if not converged and not (fresh and step == 0 and not singular):
            return step, STALE, sweeps
        total = 0.0
        for i in range(n):
            total += q_star[i] + v_star[i] + x[i]
        if not np.isfinite(total):
            return step, NON_FINITE, sweeps
        if history > 1:  # the earlier accelerations move one place back
            for h in range(history - 3, -1, -1):
                a_prev[h + 1] = a_prev[h]
            a_prev[0] = a
        for i in range(n):
            q[i] = q_star[i] + bdt2 * x[i]
            v[i] = v_star[i] + gdt * x[i]
            a[i] = x[i]
        if (step0 + step + 1) % out_every == 0 and saved < out_q.shape[0]:
            out_q[saved] = q
            out_v[saved] = v
            saved += 1
    return coef_m.shape[0], OK, sweeps
