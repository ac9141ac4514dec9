"""A direct solver for bordered (arrow) sparse matrices (theory §6, §8.1–8.3).

With a finite-element membrane basis every system matrix of the sail, and every combination
of them that an analysis factors (the effective matrix M + γΔt G + βΔt² K of the Newmark step,
K for the modes, the quadratic a²M + aG + K of the frozen problem, each symmetry class of
theory §11), has the structure of the lifting of theory §6: the membrane coordinates of
different quadrants never couple, and the few boom coordinates couple to every membrane node of
their quadrants. Ordered membrane-first by quadrant the matrix is an arrow,

.. code-block:: text

    A = [ A₁          C₁  ]
        [     ⋱       ⋮   ]
        [         Aₙ  Cₙ  ]
        [ R₁  …   Rₙ  A_BB]

with sparse diagonal blocks Aᵢ and a dense border of n_B coordinates per boom. A general sparse
ordering cannot keep the dense border last, and the border rows fill the factor (P2, N = 16:
30 times the nonzeros of the blocks' own factors). :class:`BorderedSolver` factors each block
on its own (SuperLU; blocks with equal matrices, such as the four quadrants of the symmetric
sail, share one factor) and closes the system with the dense Schur complement on the border,

    S = A_BB − Σᵢ Rᵢ Xᵢ,   Xᵢ = Aᵢ⁻¹ Cᵢ,

so that A x = b is solved exactly by yᵢ = Aᵢ⁻¹ bᵢ, S x_B = b_B − Σᵢ Rᵢ yᵢ, xᵢ = yᵢ − Xᵢ x_B.
The triangular solves run in a compiled kernel (:mod:`sailsim.kernels.bordered`), which the
sparse Newmark also calls from its compiled step loop.

The solver knows nothing about sails: it takes a matrix, the border indices and the blocks'
index sets (for a model, :func:`sailsim.model.layout.arrow_partition` gives them).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from ..errors import NotBorderedError
from ..kernels.bordered import bordered_solve

#: SuperLU column ordering of the blocks: minimum degree on Aᵀ + A suits their near-symmetric
#: structure (P2, N = 16 quadrant block: 14 k nonzeros in L + U, against 17 k with COLAMD).
PERMC_SPEC = "MMD_AT_PLUS_A"


#: The per-group arrays of the packed factor, in the order of
#: :func:`sailsim.kernels.bordered.bordered_solve` (after border, schur_lu, schur_piv).
_PACKED = (
    "lu_row",
    "l_ptr",
    "l_idx",
    "l_val",
    "u_ptr",
    "u_idx",
    "u_val",
    "u_dinv",
    "slot",
    "gather",
    "scatter",
    "r_ptr",
    "r_rows",
    "r_val_ptr",
    "r_val",
    "r_map",
    "x_ptr",
    "x_cols",
    "x_val_ptr",
    "x_val",
    "x_map",
)
#: The dtype of the column indices the compiled loops gather through: unsigned, so that numba
#: does not guard each load against a negative (wrap-around) index, which keeps LLVM from
#: vectorising the loads (measured: the quadrant-local product 2.3× faster, the triangular solves
#: 1.4×).
_INDEX = np.uint64
#: The names of the entries of ``BorderedSolver.packed``, in order.
PACKED_NAMES = ("border", "schur_lu", "schur_piv", *_PACKED)
#: Pointer arrays (one entry per group, plus the end) and the array each points into.
_POINTERS = (
    ("lu_row", "u_dinv"),
    ("slot", "gather"),
    ("r_ptr", "r_rows"),
    ("r_val_ptr", "r_val"),
    ("x_ptr", "x_cols"),
    ("x_val_ptr", "x_val"),
)


def _index_array(indices, name: str, n: int) -> np.ndarray:
    out = np.asarray(indices, dtype=np.int64).ravel()
    if out.size and (out.min() < 0 or out.max() >= n):
        raise NotBorderedError(f"{name} has indices outside 0 … {n - 1}")
    return out


def check_arrow(matrix, border, blocks) -> tuple[np.ndarray, list[np.ndarray]]:
    """Check that ``border`` and ``blocks`` partition the unknowns of the square ``matrix``
    and that no entry couples two different blocks; return them as int64 index arrays.

    Parameters
    ----------
    matrix : scipy.sparse matrix or array, (n, n)
    border : array_like of int
        Indices of the border unknowns (any order; the Schur complement uses this order).
    blocks : sequence of array_like of int
        Index set of each block.

    Returns
    -------
    border : numpy.ndarray
    blocks : list of numpy.ndarray

    Raises
    ------
    NotBorderedError
        If the index sets overlap, miss an unknown, or two blocks are coupled.
    """
    n = matrix.shape[0]
    if matrix.shape != (n, n):
        raise NotBorderedError(f"the matrix must be square, got shape {matrix.shape}")
    border = _index_array(border, "border", n)
    blocks = [_index_array(b, f"block {i}", n) for i, b in enumerate(blocks)]
    label = np.full(n, -2, dtype=np.int64)
    for i, idx in [(-1, border), *enumerate(blocks)]:
        if (label[idx] != -2).any() or np.unique(idx).size != idx.size:
            raise NotBorderedError("the border and the blocks overlap")
        label[idx] = i
    if (label == -2).any():
        raise NotBorderedError(
            f"{int((label == -2).sum())} unknowns are in no block and not in the border"
        )
    coo = sp.coo_matrix(matrix)
    rows, cols = label[coo.row], label[coo.col]
    coupled = (rows >= 0) & (cols >= 0) & (rows != cols) & (coo.data != 0)
    if coupled.any():
        raise NotBorderedError(f"{int(coupled.sum())} entries couple two different blocks")
    return border, blocks


def _solve_superlu(lu, rhs: np.ndarray) -> np.ndarray:
    """lu.solve for a dense (n, k) ``rhs``, also complex with a real factor."""
    if np.iscomplexobj(rhs) and lu.L.dtype.kind != "c":
        return _solve_superlu(lu, rhs.real) + 1j * _solve_superlu(lu, rhs.imag)
    if rhs.shape[1] == 0:
        return np.zeros(rhs.shape, dtype=np.result_type(lu.L.dtype, rhs.dtype))
    return lu.solve(np.asfortranarray(rhs, dtype=np.result_type(lu.L.dtype, rhs.dtype)))


def _csr(matrix) -> sp.csr_matrix:
    """``matrix`` as CSR with sorted indices and no duplicates (its explicit zeros kept, so that
    matrices assembled on one pattern keep it)."""
    out = sp.csr_matrix(matrix)
    if out.dtype.kind not in "fc":
        out = out.astype(float)
    if not out.has_canonical_format:
        out = out.copy()
        out.sum_duplicates()
    return out


def _off_diagonal_rows(triangle) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CSR (indptr, indices, data) of a SuperLU triangle without its diagonal."""
    t = sp.csr_matrix(triangle)
    rows = np.repeat(np.arange(t.shape[0]), np.diff(t.indptr))
    keep = t.indices != rows
    indptr = np.zeros(t.shape[0] + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows[keep], minlength=t.shape[0]), out=indptr[1:])
    return indptr, t.indices[keep], t.data[keep]


class _ArrowLayout:
    """Where the pieces of a bordered matrix sit in the data of a CSR matrix of one sparsity
    pattern: each block's CSC pattern, and the entries of the border rows Rᵢ, the border
    columns Cᵢ and the border block A_BB. Built once, it lets matrices of the same pattern
    (the Newmark effective matrix at another step) be factored without sparse indexing."""

    def __init__(self, a: sp.csr_matrix, border: np.ndarray, blocks: list[np.ndarray]):
        self.indptr, self.indices = a.indptr, a.indices
        track = sp.csr_matrix((np.arange(1.0, a.nnz + 1.0), a.indices, a.indptr), shape=a.shape)

        def where(sub) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            sub = sp.coo_matrix(sub)
            return sub.row.astype(np.int64), sub.col.astype(np.int64), sub.data.astype(np.int64) - 1

        self.block_patterns = []
        for idx in blocks:
            sub = sp.csc_matrix(track[idx][:, idx])
            sub.sort_indices()
            self.block_patterns.append((sub.indptr, sub.indices, sub.data.astype(np.int64) - 1))
        self.border_block = where(track[border][:, border])
        to_border, from_border = track[border].tocsc(), track[:, border].tocsr()
        self.rows, self.columns = [], []  # per block: (coupled border indices, entries)
        for idx in blocks:
            r, c, pos = where(to_border[:, idx])
            rows = np.unique(r)
            self.rows.append((rows, (np.searchsorted(rows, r), c, pos)))
            r, c, pos = where(from_border[idx])
            cols = np.unique(c)
            self.columns.append((cols, (r, np.searchsorted(cols, c), pos)))

    def matches(self, a: sp.csr_matrix) -> bool:
        return (a.indices is self.indices and a.indptr is self.indptr) or (
            np.array_equal(a.indptr, self.indptr) and np.array_equal(a.indices, self.indices)
        )

    @staticmethod
    def dense(values: np.ndarray, shape, entries, dtype) -> np.ndarray:
        out = np.zeros(shape, dtype=dtype)
        rows, cols, pos = entries
        out[rows, cols] = values[pos]
        return out


#: The layouts of the last few patterns factored, newest first: (indptr, indices, border,
#: blocks, layout), the index arrays copied. A matrix of one of these patterns with the same
#: border and blocks (matrices assembled on one pattern, as the frozen solve's symmetry
#: classes at every shift are) reuses its layout without checking the arrow again: the check
#: depends on the pattern and the partition only (an entry that is zero couples nothing).
_LAYOUTS: list = []
_LAYOUT_CACHE = 8


def _same(a: np.ndarray, b) -> bool:
    b = np.asarray(b).ravel()
    return a.shape == b.shape and np.array_equal(a, b)


def _cached_layout(a: sp.csr_matrix, border, blocks) -> _ArrowLayout | None:
    for indptr, indices, ref_border, ref_blocks, layout in _LAYOUTS:
        if (
            indices.size == a.indices.size
            and len(blocks) == len(ref_blocks)
            and _same(indptr, a.indptr)
            and _same(indices, a.indices)
            and _same(ref_border, border)
            and all(_same(ref, b) for ref, b in zip(ref_blocks, blocks, strict=True))
        ):
            return layout
    return None


class BorderedSolver:
    """LU factorization of a bordered (arrow) sparse matrix: sparse factors of the diagonal
    blocks, dense Schur complement on the border (module docstring).

    Parameters
    ----------
    matrix : scipy.sparse matrix or array, (n, n), real or complex
        The matrix A. No two blocks may be coupled (checked).
    border : array_like of int
        Indices of the border unknowns (e.g. the boom coordinates).
    blocks : sequence of array_like of int
        Index sets of the blocks (e.g. each quadrant's membrane coordinates); with the border
        they must partition 0 … n − 1.
    permc_spec : str, optional
        SuperLU's column ordering for the block factors.

    Raises
    ------
    NotBorderedError
        If the matrix is not an arrow in this partition (:func:`check_arrow`).
    RuntimeError
        If a block or the Schur complement is exactly singular (as SuperLU raises).

    Notes
    -----
    Blocks whose matrices are equal entry for entry share one factor, and they are solved side
    by side. A block of a complex matrix whose entries are all real (a symmetry class of
    theory §11 has a complex border but real membrane blocks) is factored in real arithmetic.
    The solve is exact block elimination: it is backward stable when the blocks are, like the
    LU of the whole matrix, and it equals a dense solve to rounding (tests: 1e-12 relative).

    Examples
    --------
    >>> import numpy as np, scipy.sparse as sp
    >>> a = sp.csr_matrix(np.array([[4.0, 0, 1], [0, 3, 1], [1, 1, 5]]))
    >>> solver = BorderedSolver(a, border=[2], blocks=[[0], [1]])
    >>> np.allclose(a @ solver.solve(np.array([1.0, 2.0, 3.0])), [1, 2, 3])
    True
    """

    def __init__(
        self,
        matrix,
        border,
        blocks,
        *,
        permc_spec: str = PERMC_SPEC,
        _layout: _ArrowLayout | None = None,
    ):
        a = _csr(matrix)
        if _layout is None:
            _layout = _cached_layout(a, border, blocks)
        if _layout is not None and _layout.matches(a):
            layout = _layout
            border = np.asarray(border, dtype=np.int64)
            blocks = [np.asarray(b, dtype=np.int64) for b in blocks]
        else:
            border, blocks = check_arrow(a, border, blocks)
            layout = _ArrowLayout(a, border, blocks)
            _LAYOUTS.insert(0, (a.indptr.copy(), a.indices.copy(), border, blocks, layout))
            del _LAYOUTS[_LAYOUT_CACHE:]
        self._layout = layout
        self._permc_spec = permc_spec
        self._buffers: dict = {}
        self.matrix = a
        self.dtype = np.result_type(a.dtype, np.float64)
        self.border = border
        self.blocks = blocks
        n_border = border.size
        values = a.data

        # -- one SuperLU factor per group of equal blocks --------------------------------------
        groups: list[tuple[tuple, list[int]]] = []
        for b, (indptr, indices, pos) in enumerate(layout.block_patterns):
            data = values[pos]
            for (ref_ptr, ref_idx, ref_data), members in groups:
                if (
                    (ref_ptr is indptr or np.array_equal(ref_ptr, indptr))
                    and np.array_equal(ref_idx, indices)
                    and np.array_equal(ref_data, data)
                ):
                    members.append(b)
                    break
            else:
                groups.append(((indptr, indices, data), [b]))
        factors = []
        for (indptr, indices, data), members in groups:
            n = blocks[members[0]].size
            if data.dtype.kind == "c" and not np.any(data.imag):
                data = np.ascontiguousarray(data.real)
            block = sp.csc_matrix((data, indices, indptr), shape=(n, n))
            factors.append(sla.splu(block, permc_spec=permc_spec) if n else None)
        self._factors = factors
        self.groups = [members for _, members in groups]

        # -- the border: couplings, Xᵢ = Aᵢ⁻¹ Cᵢ and the Schur complement ----------------------
        couplings = self._couplings(values, a.dtype)
        schur = layout.dense(values, (n_border, n_border), layout.border_block, self.dtype)
        for rows, rb, cols, xb in couplings:
            if cols.size and rows.size:
                schur[np.ix_(rows, cols)] -= rb @ xb
        if n_border:
            if not np.all(np.isfinite(schur)):
                raise RuntimeError("the Schur complement on the border is not finite")
            schur_lu, schur_piv = scipy.linalg.lu_factor(schur, check_finite=False)
            if np.any(np.diag(schur_lu) == 0):
                raise RuntimeError("the Schur complement on the border is exactly singular")
        else:
            schur_lu, schur_piv = np.zeros((0, 0), dtype=self.dtype), np.zeros(0, np.int32)
        self.packed = self._pack(factors, couplings, schur_lu, schur_piv)

    def _couplings(self, values: np.ndarray, dtype) -> list:
        """Per block of the matrix with CSR data ``values`` (this solver's pattern): (border
        rows it couples to, those rows of Rᵢ, border columns, Xᵢ = Aᵢ⁻¹ Cᵢ with *this
        solver's* block factors)."""
        layout, blocks = self._layout, self.blocks
        couplings: list = [None] * len(blocks)
        for lu, members in zip(self._factors, self.groups, strict=True):
            parts = []
            for b in members:
                cols, entries = layout.columns[b]
                parts.append(layout.dense(values, (blocks[b].size, cols.size), entries, dtype))
            width = sum(p.shape[1] for p in parts)
            solved = (
                _solve_superlu(lu, np.hstack(parts))
                if lu is not None
                else np.zeros((0, width), dtype=self.dtype)
            )
            start = 0
            for b, part in zip(members, parts, strict=True):
                xb = solved[:, start : start + part.shape[1]]
                start += part.shape[1]
                rows, entries = layout.rows[b]
                rb = layout.dense(values, (rows.size, blocks[b].size), entries, dtype)
                couplings[b] = (rows, rb, layout.columns[b][0], xb)
        return couplings

    def border_terms(self, matrices) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The border terms of other matrices Uₖ of this solver's pattern, laid out for the
        compiled solve: their border rows Rᵢ and their Xᵢ = A_ref,ᵢ⁻¹ Cᵢ with *this*
        solver's block factors (A_ref the blocks of the factored matrix), each shaped like the
        packed ``r_val`` and ``x_val`` (rows ``(len(matrices), size)``), and the Schur
        products Zₖₗ = Σᵢ Rᵢ(Uₖ) Xᵢ(Uₗ) on the border, (k, l, n_border, n_border).

        A matrix S = Σₖ sₖ Uₖ whose blocks equal α A_ref then has the packed border
        ``Σₖ sₖ R(Uₖ)``, ``Σₖ (sₖ/α) X(Uₖ)`` and the Schur complement
        ``S_BB − Σₖₗ sₖ sₗ Zₖₗ / α`` (exactly; approximately where its blocks are only near
        α A_ref): the bordered Newmark's preconditioner at every step
        (:mod:`sailsim.simulation.bordered_newmark`)."""
        nb = self.border.size
        terms = []
        for m in matrices:
            m = _csr(m)
            if not self._layout.matches(m):
                raise ValueError("border_terms: a matrix of another sparsity pattern")
            terms.append(self._couplings(m.data, self.dtype))
        packed = [self._pack_couplings(c) for c in terms]
        r_val = np.stack([r for r, _ in packed])
        x_val = np.stack([x for _, x in packed])
        z = np.zeros((len(terms), len(terms), nb, nb), dtype=self.dtype)
        for k, ck in enumerate(terms):
            for l_, cl in enumerate(terms):
                for (rows, rb, _, _), (_, _, cols, xb) in zip(ck, cl, strict=True):
                    if rows.size and cols.size:
                        z[k, l_][np.ix_(rows, cols)] += rb @ xb
        return r_val, x_val, z

    def _pack_couplings(self, couplings) -> tuple[np.ndarray, np.ndarray]:
        """The packed ``r_val`` and ``x_val`` of per-block couplings (:meth:`_couplings`)."""
        r_parts, x_parts = [], []
        for lu, members in zip(self._factors, self.groups, strict=True):
            n = self.blocks[members[0]].size
            if n == 0 or lu is None:
                continue
            order = np.empty(n, dtype=np.int64)
            order[lu.perm_c] = np.arange(n)
            _, r_val, _, x_val = self._coupling_arrays(couplings, members, order)
            r_parts.append(r_val.ravel())
            x_parts.append(x_val.ravel())
        cat = lambda parts: np.concatenate(parts) if parts else np.zeros(0, self.dtype)  # noqa: E731
        return cat(r_parts), cat(x_parts)

    def _coupling_arrays(self, couplings, members, order):
        """(rows, r_val, cols, x_val) of one group, in the factor's row ``order``."""
        n, m = self.blocks[members[0]].size, len(members)
        n_r = max(couplings[b][0].size for b in members)
        n_x = max(couplings[b][2].size for b in members)
        rows = np.full((m, n_r), -1, dtype=np.int64)
        r_val = np.zeros((m, n_r, n), dtype=self.dtype)
        cols = np.zeros((m, n_x), dtype=np.int64)
        x_val = np.zeros((m, n_x, n), dtype=self.dtype)
        for s, b in enumerate(members):
            b_rows, b_r, b_cols, b_x = couplings[b]
            rows[s, : b_rows.size] = b_rows
            r_val[s, : b_rows.size] = b_r[:, order]
            cols[s, : b_cols.size] = b_cols
            x_val[s, : b_cols.size] = b_x[order].T
        return rows, r_val, cols, x_val

    def refactored(self, matrix) -> BorderedSolver:
        """The solver of another matrix with the same border, blocks and sparsity pattern
        (e.g. the Newmark effective matrix at a later step); the pattern's bookkeeping is
        reused, and a matrix of another pattern is checked and laid out anew."""
        return BorderedSolver(
            matrix, self.border, self.blocks, permc_spec=self._permc_spec, _layout=self._layout
        )

    # -- packing for the compiled kernel ----------------------------------------------------
    def _pack(self, factors, couplings, schur_lu, schur_piv) -> tuple:
        """The arrays of :func:`sailsim.kernels.bordered.bordered_solve`, group by group."""
        factor_dtype: type = float
        triangles = []
        for lu in factors:
            lower, upper = (lu.L, lu.U) if lu is not None else (None, None)
            triangles.append((lower, upper))
            if lower is not None and lower.dtype.kind == "c":
                factor_dtype = complex
        parts: dict[str, list] = {key: [] for key in _PACKED}
        counts = dict.fromkeys(parts, 0)
        self.factor_nonzeros = 0

        def add(key, array, dtype):
            parts[key].append(np.asarray(array, dtype=dtype).ravel())
            counts[key] += parts[key][-1].size

        for (lower, upper), members in zip(triangles, self.groups, strict=True):
            n, m = self.blocks[members[0]].size, len(members)
            for key, name in _POINTERS:
                add(key, [counts[name]], np.int64)
            if n == 0:
                for key in ("l_ptr", "u_ptr"):
                    add(key, [counts[key.replace("ptr", "idx")]], _INDEX)
                continue
            assert lower is not None and upper is not None  # a non-empty block has a factor
            self.factor_nonzeros += lower.nnz + upper.nnz
            lu = factors[self.groups.index(members)]
            for key, tri in (("l", lower), ("u", upper)):
                indptr, indices, data = _off_diagonal_rows(tri)
                add(f"{key}_ptr", indptr + counts[f"{key}_idx"], _INDEX)
                add(f"{key}_idx", indices, _INDEX)
                add(f"{key}_val", data, factor_dtype)
            add("u_dinv", 1.0 / upper.diagonal(), factor_dtype)
            order = np.empty(n, dtype=np.int64)  # factor row → block position (W[i] = y[order[i]])
            order[lu.perm_c] = np.arange(n)
            gather = np.empty((n, m), dtype=np.int64)
            scatter = np.empty((n, m), dtype=np.int64)
            for s, b in enumerate(members):
                gather[lu.perm_r, s] = self.blocks[b]
                scatter[:, s] = self.blocks[b][order]
            add("gather", gather, np.int64)
            add("scatter", scatter, np.int64)
            rows, r_val, cols, x_val = self._coupling_arrays(couplings, members, order)
            add("r_rows", rows, np.int64)
            add("r_val", r_val, self.dtype)
            add("r_map", np.arange(rows.size), np.int64)
            add("x_cols", cols, np.int64)
            add("x_val", x_val, self.dtype)
            add("x_map", np.arange(cols.size), np.int64)
        for key, name in _POINTERS:
            add(key, [counts[name]], np.int64)
        dtypes = {
            "l_ptr": _INDEX,
            "l_idx": _INDEX,
            "u_ptr": _INDEX,
            "u_idx": _INDEX,
            "l_val": factor_dtype,
            "u_val": factor_dtype,
            "u_dinv": factor_dtype,
            "r_val": self.dtype,
            "x_val": self.dtype,
        }

        def cat(key):
            dtype: Any = dtypes.get(key, np.int64)
            return np.ascontiguousarray(
                np.concatenate(parts[key]) if parts[key] else np.zeros(0), dtype=dtype
            )

        return (
            self.border,
            np.ascontiguousarray(schur_lu, dtype=self.dtype),
            np.asarray(schur_piv, dtype=np.int64),
            *(cat(key) for key in _PACKED),
        )

    # -- use ----------------------------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, int]:
        return self.matrix.shape

    def work_size(self, columns: int = 1) -> int:
        """Length of the ``work`` array that :func:`sailsim.kernels.bordered.bordered_solve`
        needs for ``columns`` right-hand sides."""
        return max(self.shape[0] * columns, 1)

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """x = A⁻¹ b for a vector (n,) or the columns of a block (n, k), real or complex.

        Parameters
        ----------
        rhs : numpy.ndarray, (n,) or (n, k)

        Returns
        -------
        numpy.ndarray
            Same shape as ``rhs``; complex if the matrix or ``rhs`` is.
        """
        b = np.asarray(rhs)
        n = self.shape[0]
        if b.shape[0] != n or b.ndim not in (1, 2):
            raise ValueError(f"right-hand side of shape {b.shape}: expected ({n},) or ({n}, k)")
        if b.dtype.kind not in "fc" or b.dtype.itemsize not in (8, 16):
            b = b.astype(np.result_type(b.dtype, np.float64))
        out_dtype = complex if self.dtype.kind == "c" or b.dtype.kind == "c" else float
        b2 = np.ascontiguousarray(b.reshape(n, -1))
        k = b2.shape[1]
        out = np.empty((n, k), dtype=out_dtype)
        if k:
            key = (k, out_dtype)
            buffers = self._buffers.get(key)
            if buffers is None:  # workspaces, kept for the next solve of this shape
                work = np.empty(self.work_size(k), dtype=out_dtype)
                buffers = self._buffers[key] = (work, np.empty((self.border.size, k), out_dtype))
            bordered_solve(self.packed, b2, out, *buffers)
        return out.reshape(b.shape)

    def matvec(self, x: np.ndarray) -> np.ndarray:
        """A x (the matrix that was factored)."""
        return self.matrix @ x

    def inverse_operator(self) -> sla.LinearOperator:
        """A⁻¹ as a :class:`scipy.sparse.linalg.LinearOperator` (e.g. ``OPinv`` of
        :func:`scipy.sparse.linalg.eigsh` for shift-invert)."""
        return sla.LinearOperator(
            self.shape, matvec=self.solve, matmat=self.solve, dtype=self.dtype
        )
