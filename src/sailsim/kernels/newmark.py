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
        row_k = A[k, k + 1 :]  # 1-D views from index 0 let LLVM vectorise the update
        for i in range(k + 1, n):
            f = A[i, k] * inv
            A[i, k] = f
            row_i = A[i, k + 1 :]
            for j in range(row_i.shape[0]):
                row_i[j] -= f * row_k[j]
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
        row = LU[i, :i]
        s = b[i]
        for j in range(row.shape[0]):
            s -= row[j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):
        row = LU[i, i + 1 :]
        tail = b[i + 1 :]
        s = b[i]
        for j in range(row.shape[0]):
            s -= row[j] * tail[j]
        b[i] = s / LU[i, i]


@jit
def _combine(out, coef, stack, weight):
    """out += weight · Σ_c coef[c] stack[c] (zero coefficients skipped)."""
    for c in range(stack.shape[0]):
        w = coef[c] * weight[c]
        if w != 0.0:
            for i in range(out.shape[0]):
                out_i = out[i]
                stack_i = stack[c, i]
                for j in range(out_i.shape[0]):
                    out_i[j] += w * stack_i[j]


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
def lu_solve_columns(LU, piv, B):
    """Solve A X = B in place for every column of the row-major (n, k) matrix ``B``."""
    n = LU.shape[0]
    for r in range(n):
        p = piv[r]
        if p != r:
            b_r = B[r]
            b_p = B[p]
            for c in range(b_r.shape[0]):
                t = b_r[c]
                b_r[c] = b_p[c]
                b_p[c] = t
    for i in range(n):
        b_i = B[i]
        for j in range(i):
            f = LU[i, j]
            b_j = B[j]
            for c in range(b_i.shape[0]):
                b_i[c] -= f * b_j[c]
    for i in range(n - 1, -1, -1):
        b_i = B[i]
        for j in range(i + 1, n):
            f = LU[i, j]
            b_j = B[j]
            for c in range(b_i.shape[0]):
                b_i[c] -= f * b_j[c]
        inv = 1.0 / LU[i, i]
        for c in range(b_i.shape[0]):
            b_i[c] *= inv


@jit
def partial_lu(A, piv, m):
    """Eliminate the first ``m`` pivots of the (n, n + k) matrix ``A`` in place (partial
    pivoting among rows < m), applying the row operations to all n + k columns.

    With A = [[D, E, R_1], [F, H, R_2]] (D: m × m) this leaves L\\U of P·D, U_12 = L⁻¹P·E and
    y = L⁻¹P·R_1 in the top rows, L_21 = F U⁻¹ and the Schur complement H − F D⁻¹ E (and
    R_2 − F D⁻¹ R_1) in the bottom rows. Returns the smallest |pivot| (0.0 = singular)."""
    n = A.shape[0]
    w = A.shape[1]
    smallest = np.inf
    for k in range(m):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, m):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                p = i
        piv[k] = p
        if big < smallest:
            smallest = big
        if big == 0.0:
            return 0.0
        if p != k:
            for j in range(w):
                t = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = t
        inv = 1.0 / A[k, k]
        row_k = A[k, k + 1 :]
        for i in range(k + 1, n):
            f = A[i, k] * inv
            A[i, k] = f
            row_i = A[i, k + 1 :]
            for j in range(row_i.shape[0]):
                row_i[j] -= f * row_k[j]
    return smallest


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

    # local order with the membrane first, so that a partial LU leaves the boom Schur block
    order = np.empty(nt, dtype=np.int64)
    for i in range(nm):
        order[i] = n2 + i
    for i in range(n2):
        order[nm + i] = i
    Qmk = np.empty_like(quad_mk)
    Qg = np.empty_like(quad_g)
    for c in range(n_qc):
        for i in range(nt):
            for j in range(nt):
                Qmk[c, i, j] = quad_mk[c, order[i], order[j]]
                Qg[c, i, j] = quad_g[c, order[i], order[j]]
    dofs = np.empty((n_quad, nt), dtype=np.int64)
    for c in range(n_quad):
        for i in range(nt):
            dofs[c, i] = quad_dofs[c, order[i]]

    q_star = np.empty(n)
    v_star = np.empty(n)
    a_new = np.empty(n)
    Gl = np.empty((nt, nt))
    Kl = np.empty((nt, nt))
    Sl = np.empty((nt, nt))
    A = np.empty((nt, nt + n_quad))  # [S_local | local loads of every quadrant]
    piv = np.empty(nm, dtype=np.int64)
    Sbs = np.empty((nbs, nbs))
    piv_b = np.empty(nbs, dtype=np.int64)
    rb = np.empty(nbs)
    Xq = np.empty((n_quad, nt))  # local q* of every quadrant, one row each
    Vq = np.empty((n_quad, nt))
    Y = np.empty((n_quad, nm))
    Xb = np.empty((n_quad, n2))
    ones_q = np.ones(n_qc)
    saved = 0

    for s in range(n_steps):
        cm = coef_m[s]
        cg = coef_g[s]
        ck = coef_k[s]
        newmark_predict(q, v, a, dt, beta, gamma, q_star, v_star)

        # -- local quadrant matrices (identical for all quadrants) -------------------------
        Gl[:] = 0.0
        Kl[:] = 0.0
        _combine(Gl, cg[:n_qc], Qg, ones_q)
        _combine(Kl, ck[:n_qc], Qmk, ones_q)
        for i in range(nt):
            for j in range(nt):
                Sl[i, j] = gdt * Gl[i, j] + bdt2 * Kl[i, j]
        _combine(Sl, cm[:n_qc], Qmk, ones_q)
        for i in range(nt):
            a_i = A[i]
            s_i = Sl[i]
            for j in range(nt):
                a_i[j] = s_i[j]

        # -- local loads −(G q̇* + K q*), one column per quadrant ---------------------------
        for c in range(n_quad):
            for j in range(nt):
                Xq[c, j] = q_star[dofs[c, j]]
                Vq[c, j] = v_star[dofs[c, j]]
            x_c = Xq[c]
            v_c = Vq[c]
            for i in range(nt):
                k_i = Kl[i]
                g_i = Gl[i]
                acc = 0.0
                for j in range(nt):
                    acc += k_i[j] * x_c[j] + g_i[j] * v_c[j]
                A[i, nt + c] = -acc

        # -- eliminate the membrane block: Schur complement and reduced loads -------------
        if partial_lu(A, piv, nm) == 0.0:
            return s, SINGULAR

        # -- boom system: boom blocks plus every quadrant's Schur complement ---------------
        Sbs[:] = 0.0
        for b in range(n_booms):
            w = boom_weight[b]
            o = b * nb
            for i in range(nb):
                acc = 0.0
                for j in range(nb):
                    m_ij = 0.0
                    g_ij = 0.0
                    k_ij = 0.0
                    for c in range(n_bc):
                        m_ij += cm[n_qc + c] * w[c] * boom_mk[c, i, j]
                        g_ij += cg[n_qc + c] * w[c] * boom_g[c, i, j]
                        k_ij += ck[n_qc + c] * w[c] * boom_mk[c, i, j]
                    acc += k_ij * q_star[o + j] + g_ij * v_star[o + j]
                    Sbs[o + i, o + j] = m_ij + gdt * g_ij + bdt2 * k_ij
                rb[o + i] = -acc
        for c in range(n_quad):
            for i in range(n2):
                gi = dofs[c, nm + i]
                rb[gi] += A[nm + i, nt + c]
                for j in range(n2):
                    Sbs[gi, dofs[c, nm + j]] += A[nm + i, nm + j]
        if lu_factor(Sbs, piv_b) == 0.0:
            return s, SINGULAR
        lu_solve(Sbs, piv_b, rb)

        # -- back-substitution: U_11 x_m = y − U_12 x_b for every quadrant ------------------
        for i in range(nbs):
            a_new[i] = rb[i]
        for c in range(n_quad):
            y = Y[c]
            xb = Xb[c]
            for j in range(n2):
                xb[j] = rb[dofs[c, nm + j]]
            for k in range(nm - 1, -1, -1):
                u_12 = A[k, nm:nt]
                u_11 = A[k, k + 1 : nm]
                tail = y[k + 1 :]
                acc = A[k, nt + c]
                for j in range(n2):
                    acc -= u_12[j] * xb[j]
                for j in range(u_11.shape[0]):
                    acc -= u_11[j] * tail[j]
                y[k] = acc / A[k, k]
            for k in range(nm):
                a_new[dofs[c, k]] = y[k]

        if not newmark_correct(q_star, v_star, a_new, dt, beta, gamma, q, v, a):
            return s, NON_FINITE
        if (s + 1) % out_every == 0 and saved < out_q.shape[0]:
            out_q[saved] = q
            out_v[saved] = v
            saved += 1
    return n_steps, OK
