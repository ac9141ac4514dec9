"""Newmark time integration of a large finite-element model with the bordered solver (theory
§6, §8.2), at a cost per step that grows with the nonzeros of one quadrant's block.

Each step solves S a = f with the effective matrix S = M + γΔt G + βΔt² K at t_{n+1}. S is a
combination Σ s_d(t) U_d of constant matrices whose weights change by O(Δt) per step. The
compiled step loop (:func:`sailsim.kernels.sparse_newmark.newmark_bordered`) solves each step
by GCR: the minimal-residual combination of the last ``HISTORY`` accelerations and of the
directions d = P⁻¹ r, S-orthogonalised; the products S d, G q̇* and K q* are formed from the
constants restricted to one quadrant (theory §6), never assembling S.

The preconditioner P of a step is S itself except in the quadrant blocks, which are those of a
*reference* S_ref scaled by one number α (the least-squares fit of the step's block values):
one sparse factor of the reference's quadrant block (:class:`sailsim.linalg.BorderedSolver`)
serves every step, while the step's own border is exact, its rows R, its columns
X = (α A_ref)⁻¹ C and its Schur complement (n_border² entries) formed from per-constant terms
prepared once per reference (:meth:`sailsim.linalg.BorderedSolver.border_terms`) and factored
at every step. Why: the border carries what changes fastest. The boom and membrane masses grow
as different powers of L, so S_ref⁻¹ S drifts by 2ΔL/L ≈ 5e-5 a step at the paper's rate,
while the quadrant blocks alone, once scaled, drift by about 1e-8 a step (measured, P2 N = 8;
theory §8.2).

A step is accepted at ‖f − S a‖ ≤ ``RTOL`` ‖f‖, the accuracy of the LU-with-refinement
scheme it replaces; when ``MAX_SWEEPS`` solves do not reach it, a new reference is factored:
S of the step half the previous reference's lifetime ahead, so that the new one serves steps
on both sides of its own (and S of that very step if such a reference fails at once; a
reference of the step itself is exact and always accepted).

Measured on the paper's deployment (P2, Δt = 1e-3 s, L̇ ≈ 0.3 m/s, 3000 steps): the history
directions leave a residual of about 1e-3 to 1e-4, and each solve gains about 1e-9 × the
reference's age in steps, so two solves reach 1e-13 and one reference serves the whole run
(N = 8, 16 and 32); the old preconditioner (the whole stale S_ref) needed three solves and a
new factorization every ≈ 300 steps. On the paper preset's cosine deployment from rest (P2,
N = 4, Δt = 1 ms, 2000 steps) the history helps less and a step takes about three solves, but
one factorization still serves them all (the old preconditioner: 14).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..kernels import sparse_newmark as kernel
from ..linalg import BorderedSolver
from ..linalg.bordered import PACKED_NAMES as _PACKED_NAMES
from ..linalg.pattern import on_one_pattern
from ..model.layout import arrow_partition

#: Relative residual ‖f − S a‖ / ‖f‖ at which a step's solve is accepted.
RTOL = 1e-13
#: Bordered solves per step before the reference factorization is renewed. Measured (P2,
#: N = 16 and 32, 3000 and 600 steps at Δt = 1e-3 s, L̇ = 0.3 m/s): two solves a step, one
#: factorization for the whole run; the third is a margin for faster deployments, where the
#: reference ages faster.
MAX_SWEEPS = 3
#: Accelerations of the last steps used as GCR directions (each costs a product with S, no
#: solve). Measured on the same runs: 2, 3, 4, 5, 6 of them leave 2.00, 1.98, 1.85, 1.43, 1.01
#: solves a step, but a product costs about a fifth of a solve and the Gram–Schmidt work grows
#: with their number: two take 0.36 ms a step at N = 16 and 1.8 ms at N = 32, six 0.38 and
#: 2.1 ms (best of three runs, load ≈ 1), so two.
HISTORY = 2


def _shared(parts: np.ndarray, cols: np.ndarray, loc: np.ndarray, n: int):
    """The packed border rows ``parts`` (k, m × n_x × n) of m blocks that share one factor
    (n rows in its order) as those of the first block, (k, n_x × n), and the row there of each
    block's border row, (m × n_x,): quadrant s's border column cols[s, t] is the first
    quadrant's column of the same local coordinate (theory §6: equal local constants). None
    unless that holds for every value (to 1e-13 of the largest), or where a block has padding
    (-1)."""
    m, n_x = cols.shape
    if n * m * n_x != parts.shape[1] or np.any(cols < 0) or m != loc.shape[0]:
        return None
    local = np.full((m, int(loc.max()) + 1), -1)
    for q in range(m):
        local[q, loc[q]] = np.arange(loc.shape[1])
    first = {int(local[0, c]): t for t, c in enumerate(cols[0])}
    try:
        row = np.array([[first[int(local[q, c])] for c in cols[q]] for q in range(m)])
    except KeyError:
        return None
    cube = parts.reshape(parts.shape[0], m, n_x, n)
    compact = np.ascontiguousarray(cube[:, 0])
    scale = max(float(np.abs(parts).max()), np.finfo(float).tiny)
    if np.abs(compact[:, row] - cube).max() > 1e-13 * scale:
        return None
    return compact.reshape(parts.shape[0], n_x * n), row.ravel().astype(np.int64)


def _border_terms(solver: BorderedSolver, data: ArrowConstants, weights: np.ndarray) -> tuple:
    """The arguments of the step loop's preconditioner for the reference ``solver`` of
    S = Σ weights[d] U_d (module docstring)."""
    r_val, x_val, z = solver.border_terms(
        [data.assemble(np.eye(data.count)[d]) for d in data.local]
    )
    packed = dict(zip(_PACKED_NAMES, solver.packed, strict=True))
    if packed["lu_row"].size != 2:  # arrow_constants checked that the quadrants are equal
        raise ValueError("the bordered Newmark needs one factor for all quadrant blocks")
    n = int(packed["lu_row"][1] - packed["lu_row"][0])
    out = []
    for values, cols in ((r_val, packed["r_rows"]), (x_val, packed["x_cols"])):
        shared = None
        if n:
            m = packed["slot"][1] // n
            shared = _shared(values, cols.reshape(m, -1), data.loc.astype(np.int64), n)
        out.extend(shared or (values, np.arange(cols.size, dtype=np.int64)))
    return (*out, z, np.ascontiguousarray(weights[data.local]), data.gram)


@dataclass(frozen=True)
class ArrowConstants:
    """The constants of a model laid out for :func:`newmark_bordered`: the distinct matrices
    among the stack and the gyroscopic stack, their boom–boom parts, their restriction to one
    quadrant's local coordinates, and their union pattern for assembling S."""

    source: tuple  # (stack, gyro_stack) these were made from
    slots: tuple[np.ndarray, np.ndarray]  # distinct index of each M/K slot, of each G slot
    count: int  # distinct constants
    border: np.ndarray
    blocks: list
    loc: np.ndarray  # (quadrants, ñ) system index of each local coordinate
    local: np.ndarray  # distinct constants with a local part
    lp_ptr: np.ndarray
    lp_idx: np.ndarray
    lp_val: np.ndarray  # (len(local), nnz)
    bb_val: np.ndarray  # (count, n_border, n_border)
    gram: np.ndarray  # (len(local),) * 2: Frobenius products of their membrane–membrane parts
    union: sp.csr_matrix  # pattern of every constant
    union_val: np.ndarray  # (count, union.nnz)

    def weights(self, c_m, c_g, c_k):
        """The model's (steps, 9) coefficients as weights of the distinct constants."""
        out = [np.zeros((c_m.shape[0], self.count)) for _ in range(3)]
        for coef, target, slots in (
            (c_m, out[0], self.slots[0]),
            (c_g, out[1], self.slots[1]),
            (c_k, out[2], self.slots[0]),
        ):
            for i, d in enumerate(slots):
                if d >= 0:
                    target[:, d] += coef[:, i]
        return out

    def assemble(self, weights: np.ndarray) -> sp.csr_matrix:
        """Σ_d weights[d] U_d as a CSR matrix."""
        u = self.union
        return sp.csr_matrix((weights @ self.union_val, u.indices, u.indptr), shape=u.shape)


def arrow_constants(stack, gyro_stack, dofs) -> ArrowConstants:
    """Lay out the sparse constants of a model with the index map ``dofs``
    (:class:`sailsim.model.layout.DofMap`) for :func:`newmark_bordered`. Raises ValueError unless
    they are the lifting of theory §6: equal numbers at every quadrant's local coordinates and
    nothing outside them but boom–boom entries (checked entry by entry)."""
    distinct: list = []
    slots = []
    for group in (stack, gyro_stack):
        index = []
        for m in group:
            m = sp.csr_matrix(m)
            m.eliminate_zeros()
            if m.nnz == 0:
                index.append(-1)
                continue
            for d, other in enumerate(distinct):
                if other is m or (other.shape == m.shape and (other != m).nnz == 0):
                    index.append(d)
                    break
            else:
                index.append(len(distinct))
                distinct.append(m)
        slots.append(np.array(index))
    border, blocks = arrow_partition(dofs)
    n = dofs.size
    in_border = np.zeros(n, dtype=bool)
    in_border[border] = True
    loc = np.stack([dofs.quadrant_dofs(i) for i in range(len(dofs.layout.quadrants))])
    restricted, bb_val = [], []
    for m in distinct:
        parts = []
        for idx in loc:
            part = sp.coo_matrix(m[idx][:, idx])
            keep = ~(in_border[idx][part.row] & in_border[idx][part.col]) & (part.data != 0)
            part = sp.csr_matrix(
                (part.data[keep], (part.row[keep], part.col[keep])), shape=part.shape
            )
            parts.append(part)
            if (abs(part - parts[0]) > 0).nnz:
                raise ValueError(
                    "the quadrants' local constants differ: not the lifting of one "
                    "quadrant's integrals"
                )
        bb = m[border][:, border].toarray()
        if sum(p.nnz for p in parts) + np.count_nonzero(bb) != m.nnz:
            raise ValueError("a constant couples coordinates outside one quadrant and its booms")
        restricted.append(parts[0])
        bb_val.append(bb)
    local = np.array([d for d, r in enumerate(restricted) if r.nnz], dtype=np.int64)
    pattern, (lp_val,) = on_one_pattern([restricted[d] for d in local])
    membrane = ~in_border[loc[0]]
    rows = np.repeat(np.arange(pattern.shape[0]), np.diff(pattern.indptr))
    inner = lp_val[:, membrane[rows] & membrane[pattern.indices]]
    union, (union_val,) = on_one_pattern(distinct)
    return ArrowConstants(
        source=(stack, gyro_stack),
        slots=(slots[0], slots[1]),
        count=len(distinct),
        border=border,
        blocks=blocks,
        loc=np.ascontiguousarray(loc, dtype=np.uint64),
        local=local,
        lp_ptr=pattern.indptr.astype(np.uint64),
        lp_idx=pattern.indices.astype(np.uint64),  # unsigned: see linalg.bordered._INDEX
        lp_val=lp_val,
        bb_val=np.ascontiguousarray(np.stack(bb_val)),
        gram=inner @ inner.T,
        union=union,
        union_val=union_val,
    )


def newmark_bordered(
    stack,
    gyro_stack,
    dofs,
    c_m,
    c_g,
    c_k,
    dt,
    beta,
    gamma,
    q,
    v,
    a,
    out_every,
    out_q,
    out_v,
    state: dict | None = None,
) -> tuple[int, int]:
    """Advance ``q, v, a`` (updated in place) over the steps whose coefficients are given
    (rows of ``c_m, c_g, c_k``), saving every ``out_every``-th state into ``out_q, out_v``.
    Returns (steps done, factorizations made). ``state`` carries the laid-out constants and the
    reference factorization from one chunk of steps to the next, and counts ``steps``,
    ``sweeps`` and ``factorizations``."""
    state = {} if state is None else state
    data = state.get("arrow")
    if data is None or data.source[0] is not stack or data.source[1] is not gyro_stack:
        data = state["arrow"] = arrow_constants(stack, gyro_stack, dofs)
        state["solver"], state["stale"] = None, True
    w_m, w_g, w_k = data.weights(np.atleast_2d(c_m), np.atleast_2d(c_g), np.atleast_2d(c_k))
    a_prev = state.get("previous_accelerations")
    if a_prev is None or a_prev.shape[0] != max(HISTORY - 1, 0):
        a_prev = state["previous_accelerations"] = np.zeros((max(HISTORY - 1, 0), a.size))
    steps = w_m.shape[0]
    done, saved, factorizations, fresh = 0, 0, 0, False
    while done < steps:
        if state.get("stale", True):
            # the reference is S half the last reference's lifetime ahead (within this chunk),
            # so that it serves steps on both sides; exactly this step's S after a failure
            ahead = (
                0 if state.get("failed") else min(state.get("lifetime", 0) // 2, steps - 1 - done)
            )
            row = done + ahead
            s = w_m[row] + gamma * dt * w_g[row] + beta * dt * dt * w_k[row]
            matrix = data.assemble(s)
            old = state.get("solver")
            solver = state["solver"] = (
                BorderedSolver(matrix, data.border, data.blocks)
                if old is None
                else old.refactored(matrix)
            )
            state["border_terms"] = _border_terms(solver, data, s)
            state["stale"], state["lifetime"] = False, state.get("age", 0)
            state["age"] = 0
            factorizations += 1
            fresh = ahead == 0
        got, status, sweeps = kernel.newmark_bordered(
            state["solver"].packed,
            data.lp_ptr,
            data.lp_idx,
            data.lp_val,
            data.local,
            data.loc,
            data.border,
            data.bb_val,
            w_m[done:],
            w_g[done:],
            w_k[done:],
            dt,
            beta,
            gamma,
            q,
            v,
            a,
            a_prev,
            done,
            out_every,
            out_q[saved:],
            out_v[saved:],
            fresh,
            RTOL,
            MAX_SWEEPS,
            HISTORY,
            *state["border_terms"],
        )
        for key, value in (("steps", got), ("sweeps", sweeps), ("factorizations", 0)):
            state[key] = state.get(key, 0) + value
        saved += (done + got) // out_every - done // out_every
        state["failed"] = status == kernel.STALE and got == 0 and not fresh
        state["age"] = state.get("age", 0) + got
        done += got
        if status == kernel.STALE and got == 0 and fresh:
            break  # a reference of this very step failed (singular): no state to go on from
        fresh = False
        if status == kernel.STALE:
            state["stale"] = True
        elif status != kernel.OK:
            break
    state["factorizations"] += factorizations
    return done, factorizations
