"""Newmark-β time stepping on plain arrays (MODEL.md §7, §8.2).

The equations are M(t) q̈ + G(t) q̇ + K(t) q = f(t), where every matrix is a fixed linear
combination of constant matrices with scalar coefficients given per time step:

    M = Σ_c m_c U_c        G = Σ_c g_c U^G_c        K = Σ_c k_c U_c

(U^G is the "gyroscopic" version of the stack, e.g. U_ab − U_abᵀ). Newmark's scheme with
parameters β, γ (average acceleration: β = ¼, γ = ½) advances (q, q̇, q̈) from t_n to t_{n+1}:

    q*  = q_n + Δt q̇_n + Δt² (½ − β) q̈_n            (predictors)
    q̇* = q̇_n + Δt (1 − γ) q̈_n
    S_{n+1} q̈_{n+1} = f_{n+1} − G_{n+1} q̇* − K_{n+1} q*,   S = M + γΔt G + βΔt² K
    q_{n+1} = q* + βΔt² q̈_{n+1}       q̇_{n+1} = q̇* + γΔt q̈_{n+1}

Two kernels share the predictor/corrector:

* :func:`newmark_dense` assembles the dense matrices each step and calls LAPACK's direct
  solver. It is the reference (and the general M, C, K path used for textbook checks).
* :func:`newmark_sail` exploits the sail's structure for speed and is equal to the direct
  solve to solver precision. A lifted matrix is Σ over quadrants of one ñ × ñ local matrix
  (the same for all quadrants) placed at the quadrant's dofs, plus a block-diagonal boom part.
  Membrane dofs of different quadrants never couple, so the system is an "arrow": the
  membrane blocks are eliminated exactly by a Schur complement onto the boom dofs. Per step
  this costs one LU of the n_M × n_M local membrane block (shared by all quadrants), n_B-wide
  solves for the coupling, and one LU of the (n_booms·n_B)² boom Schur complement — instead of
  an LU of the full n̄ × n̄ matrix. The local matrices are assembled once per step, not once per
  quadrant.

Both kernels run a chunk of steps, update (q, q̇, q̈) in place, write every ``out_every``-th
state to the output arrays, and return ``(steps_done, status)``: status 0 = all steps done,
1 = the next state would be non-finite, 2 = the effective matrix is singular. On a non-zero
status the state arrays hold the last good state (after ``steps_done`` steps).
"""

from __future__ import annotations

import numpy as np

from .jit import jit

OK, NON_FINITE, SINGULAR = 0, 1, 2


@jit
def newmark_predict(q, v, a, dt, beta, gamma, q_star, v_star):
    """q* = q + Δt q̇ + Δt²(½ − β) q̈ and q̇* = q̇ + Δt(1 − γ) q̈."""
    c_q = dt * dt * (0.5 - beta)
    c_v = dt * (1.0 - gamma)
    for i in range(q.shape[0]):
        q_star[i] = q[i] + dt * v[i] + c_q * a[i]
        v_star[i] = v[i] + c_v * a[i]


@jit
def newmark_correct(q_star, v_star, a_new, dt, beta, gamma, q, v, a):
    """Commit q = q* + βΔt² q̈, q̇ = q̇* + γΔt q̈ if all finite; return False otherwise."""
    bdt2 = beta * dt * dt
    gdt = gamma * dt
    total = 0.0
    for i in range(q_star.shape[0]):
        total += q_star[i] + bdt2 * a_new[i] + v_star[i] + gdt * a_new[i] + a_new[i]
    if not np.isfinite(total):
        return False
    for i in range(q_star.shape[0]):
        q[i] = q_star[i] + bdt2 * a_new[i]
        v[i] = v_star[i] + gdt * a_new[i]
        a[i] = a_new[i]
    return True


@jit
def lu_factor(A, piv):
    """In-place LU with partial pivoting of the square matrix ``A`` (row-major, PA = LU).
    Returns the smallest |pivot| (0.0 means singular)."""
    n = A.shape[0]
    smallest = np.inf
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                p = i
        piv[k] = p
        if big < smallest:
            smallest = big
        if big == 0.0:
            return 0.0
        if p != k:
            for j in range(n):
                t = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = t
        inv = 1.0 / A[k, k]
        for i in range(k + 1, n):
            f = A[i, k] * inv
            A[i, k] = f
            if f != 0.0:
                for j in range(k + 1, n):
                    A[i, j] -= f * A[k, j]
    return smallest


@jit
def lu_solve(LU, piv, b):
    """Solve A x = b in place for the factors of :func:`lu_factor`."""
    n = LU.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            t = b[k]
            b[k] = b[p]
            b[p] = t
    for i in range(n):
        s = b[i]
        for j in range(i):
            s -= LU[i, j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= LU[i, j] * b[j]
        b[i] = s / LU[i, i]


@jit
def _combine(out, coef, stack, weight):
    """out += weight · Σ_c coef[c] stack[c] (zero coefficients skipped)."""
    n0, n1 = out.shape
    for c in range(stack.shape[0]):
        w = coef[c] * weight[c]
        if w != 0.0:
            for i in range(n0):
                for j in range(n1):
                    out[i, j] += w * stack[c, i, j]


@jit
def newmark_dense(
    stack_mk, stack_g, coef_m, coef_g, coef_k, force, dt, beta, gamma, q, v, a, out_every,
    out_q, out_v,
):  # fmt: skip
    """Reference Newmark kernel: dense assembly and a LAPACK direct solve every step.

    stack_mk (n_c, n, n) weighted by coef_m and coef_k (n_steps, n_c) gives M and K;
    stack_g (n_c, n, n) weighted by coef_g gives G (any damping matrix C). ``force`` is
    (n_steps, n) with f at t_{n+1}, or (0, n) for f = 0.
    """
    n = q.shape[0]
    n_steps = coef_m.shape[0]
    bdt2 = beta * dt * dt
    gdt = gamma * dt
    ones = np.ones(stack_mk.shape[0])
    ones_g = np.ones(stack_g.shape[0])
    q_star = np.empty(n)
    v_star = np.empty(n)
    M = np.empty((n, n))
    G = np.empty((n, n))
    K = np.empty((n, n))
    rhs = np.empty(n)
    saved = 0
    for s in range(n_steps):
        newmark_predict(q, v, a, dt, beta, gamma, q_star, v_star)
        M[:] = 0.0
        G[:] = 0.0
        K[:] = 0.0
        _combine(M, coef_m[s], stack_mk, ones)
        _combine(G, coef_g[s], stack_g, ones_g)
        _combine(K, coef_k[s], stack_mk, ones)
        S = M + gdt * G + bdt2 * K
        for i in range(n):
            acc = force[s, i] if force.shape[0] > 0 else 0.0
            for j in range(n):
                acc -= G[i, j] * v_star[j] + K[i, j] * q_star[j]
            rhs[i] = acc
        a_new = np.linalg.solve(S, rhs)
        if not newmark_correct(q_star, v_star, a_new, dt, beta, gamma, q, v, a):
            return s, NON_FINITE
        if (s + 1) % out_every == 0 and saved < out_q.shape[0]:
            out_q[saved] = q
            out_v[saved] = v
            saved += 1
    return n_steps, OK


@jit
def newmark_sail(
    quad_mk, quad_g, boom_mk, boom_g, boom_weight, quad_dofs, coef_m, coef_g, coef_k, dt, beta,
    gamma, q, v, a, out_every, out_q, out_v,
):  # fmt: skip
    """Structured Newmark kernel for a sail layout (exact Schur elimination, see module doc).

    quad_mk, quad_g : (n_qc, ñ, ñ) local quadrant constants (M/K and G versions)
    boom_mk, boom_g : (n_bc, n_B, n_B) boom constants (M/K and G versions)
    boom_weight     : (n_booms, n_bc) weight of each boom constant on each boom
    quad_dofs       : (n_quadrants, ñ) system dofs of each quadrant's local vector
                      [first boom (n_B), second boom (n_B), membrane (n_M)]; boom b owns the
                      system dofs b·n_B … (b + 1)·n_B − 1
    coef_m/g/k      : (n_steps, n_qc + n_bc) coefficients at t_{n+1}, membrane slots first
    """
    n = q.shape[0]
    n_steps = coef_m.shape[0]
    n_qc = quad_mk.shape[0]
    n_bc = boom_mk.shape[0]
    nt = quad_mk.shape[1]
    nb = boom_mk.shape[1]
    n_booms = boom_weight.shape[0]
    n_quad = quad_dofs.shape[0]
    n2 = 2 * nb
    nm = nt - n2
    nbs = n_booms * nb
    bdt2 = beta * dt * dt
    gdt = gamma * dt

    q_star = np.empty(n)
    v_star = np.empty(n)
    a_new = np.empty(n)
    Ml = np.empty((nt, nt))
    Gl = np.empty((nt, nt))
    Kl = np.empty((nt, nt))
    Sl = np.empty((nt, nt))
    Mb = np.empty((nb, nb))
    Gb = np.empty((nb, nb))
    Kb = np.empty((nb, nb))
    D = np.empty((nm, nm))
    piv_d = np.empty(nm, dtype=np.int64)
    WT = np.empty((n2, nm))  # rows: D⁻¹ E columns
    Sbs = np.empty((nbs, nbs))
    piv_b = np.empty(nbs, dtype=np.int64)
    rhs = np.empty(n)
    rb = np.empty(nbs)
    ym = np.empty((n_quad, nm))
    xl = np.empty(nt)
    yl = np.empty(nt)
    col = np.empty(nm)
    ones_q = np.ones(n_qc)
    saved = 0

    for s in range(n_steps):
        cm = coef_m[s]
        cg = coef_g[s]
        ck = coef_k[s]
        newmark_predict(q, v, a, dt, beta, gamma, q_star, v_star)

        # -- local quadrant matrices (identical for all quadrants) -------------------------
        Ml[:] = 0.0
        Gl[:] = 0.0
        Kl[:] = 0.0
        _combine(Ml, cm[:n_qc], quad_mk, ones_q)
        _combine(Gl, cg[:n_qc], quad_g, ones_q)
        _combine(Kl, ck[:n_qc], quad_mk, ones_q)
        for i in range(nt):
            for j in range(nt):
                Sl[i, j] = Ml[i, j] + gdt * Gl[i, j] + bdt2 * Kl[i, j]

        # -- right-hand side −(G q̇* + K q*), quadrants then booms --------------------------
        rhs[:] = 0.0
        for qd in range(n_quad):
            for j in range(nt):
                xl[j] = q_star[quad_dofs[qd, j]]
                yl[j] = v_star[quad_dofs[qd, j]]
            for i in range(nt):
                acc = 0.0
                for j in range(nt):
                    acc += Kl[i, j] * xl[j] + Gl[i, j] * yl[j]
                rhs[quad_dofs[qd, i]] -= acc

        # -- boom Schur complement: boom blocks first --------------------------------------
        Sbs[:] = 0.0
        for b in range(n_booms):
            Mb[:] = 0.0
            Gb[:] = 0.0
            Kb[:] = 0.0
            _combine(Mb, cm[n_qc:], boom_mk, boom_weight[b])
            _combine(Gb, cg[n_qc:], boom_g, boom_weight[b])
            _combine(Kb, ck[n_qc:], boom_mk, boom_weight[b])
            o = b * nb
            for i in range(nb):
                acc = 0.0
                for j in range(nb):
                    acc += Kb[i, j] * q_star[o + j] + Gb[i, j] * v_star[o + j]
                    Sbs[o + i, o + j] = Mb[i, j] + gdt * Gb[i, j] + bdt2 * Kb[i, j]
                rhs[o + i] -= acc

        # -- eliminate the membrane block D = S_mm (shared by all quadrants) ---------------
        for i in range(nm):
            for j in range(nm):
                D[i, j] = Sl[n2 + i, n2 + j]
        if lu_factor(D, piv_d) == 0.0:
            return s, SINGULAR
        for j in range(n2):
            for i in range(nm):
                col[i] = Sl[n2 + i, j]
            lu_solve(D, piv_d, col)
            for i in range(nm):
                WT[j, i] = col[i]
        # local Schur complement S_bb − S_bm D⁻¹ S_mb, lifted onto the boom system
        for qd in range(n_quad):
            for i in range(n2):
                gi = quad_dofs[qd, i]
                for j in range(n2):
                    acc = Sl[i, j]
                    for k in range(nm):
                        acc -= Sl[i, n2 + k] * WT[j, k]
                    Sbs[gi, quad_dofs[qd, j]] += acc
        if lu_factor(Sbs, piv_b) == 0.0:
            return s, SINGULAR

        # -- solve ---------------------------------------------------------------------------
        for i in range(nbs):
            rb[i] = rhs[i]
        for qd in range(n_quad):
            for k in range(nm):
                ym[qd, k] = rhs[quad_dofs[qd, n2 + k]]
            lu_solve(D, piv_d, ym[qd])
            for i in range(n2):
                acc = 0.0
                for k in range(nm):
                    acc += Sl[i, n2 + k] * ym[qd, k]
                rb[quad_dofs[qd, i]] -= acc
        lu_solve(Sbs, piv_b, rb)
        for i in range(nbs):
            a_new[i] = rb[i]
        for qd in range(n_quad):
            for k in range(nm):
                acc = ym[qd, k]
                for j in range(n2):
                    acc -= WT[j, k] * rb[quad_dofs[qd, j]]
                a_new[quad_dofs[qd, n2 + k]] = acc

        if not newmark_correct(q_star, v_star, a_new, dt, beta, gamma, q, v, a):
            return s, NON_FINITE
        if (s + 1) % out_every == 0 and saved < out_q.shape[0]:
            out_q[saved] = q
            out_v[saved] = v
            saved += 1
    return n_steps, OK
