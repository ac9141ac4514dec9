"""Sparse matrices of one shape laid out on one sparsity pattern, the union of theirs, so that
any weighted sum of them is a product of the weights with their value rows (no sparse
addition per sum; the Newmark step loop and the frozen solve's symmetry classes)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def on_one_pattern(*groups) -> tuple[sp.csr_matrix, list[np.ndarray]]:
    """The union pattern of matrices of one shape and each matrix's values on it.

    Parameters
    ----------
    *groups : sequence of scipy.sparse matrices or arrays
        Groups of matrices, all of one shape.

    Returns
    -------
    pattern : scipy.sparse.csr_matrix
        The union of their sparsity patterns, rows and columns sorted, data ones.
    values : list of numpy.ndarray
        Per group, its matrices' values on ``pattern``'s entries, (len(group), nnz), of the
        group's own dtype (at least float). Duplicate entries are summed; an explicit zero
        keeps its place in the pattern.

    Examples
    --------
    >>> import numpy as np, scipy.sparse as sp
    >>> a, b = sp.csr_matrix(np.eye(2)), sp.csr_matrix(np.array([[0, 2.0], [0, 0]]))
    >>> pattern, (values,) = on_one_pattern([a, b])
    >>> (values.T @ [1.0, 3.0]).tolist()  # a + 3 b on the pattern's entries
    [1.0, 6.0, 1.0]
    """
    coos = [[sp.coo_matrix(x) for x in group] for group in groups]
    flat = [c for group in coos for c in group]
    n, width = flat[0].shape
    keys = [[c.row.astype(np.int64) * width + c.col for c in group] for group in coos]
    key = np.unique(np.concatenate([k for group in keys for k in group]))
    # rows sorted, each row's columns sorted: the CSR data order is the order of ``key``
    pattern = sp.csr_matrix((np.ones(key.size), (key // width, key % width)), shape=(n, width))
    values = []
    for group, group_keys in zip(coos, keys, strict=True):
        dtype = np.result_type(*(c.dtype for c in group), float)
        out = np.zeros((len(group), key.size), dtype=dtype)
        for row, c, k in zip(out, group, group_keys, strict=True):
            np.add.at(row, np.searchsorted(key, k), c.data)
        values.append(out)
    return pattern, values
