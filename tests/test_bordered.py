"""The bordered (arrow) solver of the finite-element models (theory §6, §8): the solve against
a dense LAPACK solve of the same matrices, its structure checks and its reuse of a pattern,
and the analyses that use it (Newmark, modes, frozen eigenvalues) against their references."""

import itertools
import math

import numpy as np
import pytest
import scipy.sparse as sp

import sailsim
import sailsim.modal
import sailsim.stability.sparse
from sailsim.linalg import BorderedSolver, NotBorderedError, check_arrow
from sailsim.linalg.bordered import PACKED_NAMES, _ArrowLayout
from sailsim.linalg.shift_invert import cyclic_blocks
from sailsim.model.initial import initial_state_from_config
from sailsim.model.layout import FULL_SAIL, SINGLE_QUADRANT, arrow_partition
from sailsim.model.profiles import profile_from_config
from sailsim.model.symmetry import CIRCULANT_RTOL, CyclicSymmetry, sail_cyclic_symmetry
from sailsim.model.system import SailModel
from sailsim.simulation.driver import simulate
from sailsim.stability import frozen_eigenvalues, frozen_model

_partition = arrow_partition


def _model(order, divisions, layout=FULL_SAIL):
    conf = sailsim.load_preset("paper-deployment")
    return SailModel.build(
        conf.parameters(10.0),
        membrane_basis="finite-element",
        layout=layout,
        element_order=order,
        mesh_divisions=divisions,
    )


def _matrices(model):
    """The matrices the analyses factor: the Newmark effective matrix S (Δt = 1e-3 s, L = 12 m,
    L̇ = 0.3 m/s, L̈ = 0.1 m/s²), the stiffness K (modes) and the frozen quadratic
    P = a²M + aG + K at the complex shift a = 0.05 + 0.4i."""
    M, G, K = model.matrices(12.0, 0.3, 0.1)
    a = 0.05 + 0.4j
    return {"S": M + 0.5e-3 * G + 0.25e-6 * K, "K": K, "P": a * a * M + a * G + K}


@pytest.mark.parametrize(
    "order, divisions, layout",
    list(itertools.product((1, 2), (4, 8), (FULL_SAIL, SINGLE_QUADRANT))),
    ids=lambda x: getattr(x, "name", str(x)),
)
def test_bordered_solve_equals_a_dense_solve(order, divisions, layout):
    """Reference: numpy.linalg.solve (LAPACK, partial pivoting) of the same dense matrix, for
    five random right-hand sides, real and complex, as a vector and as a block. The bordered
    solve is exact block elimination, so the two differ by rounding only: observed at most
    2.2e-14 relative (Frobenius norm) over these cases, whose condition numbers reach 8e8 (K,
    P2, N = 8); tolerance 1e-12. The four quadrant blocks of the full sail share one factor."""
    model = _model(order, divisions, layout)
    rng = np.random.default_rng(order * 100 + divisions)
    for name, matrix in _matrices(model).items():
        solver = BorderedSolver(matrix, *_partition(model.dofs))
        assert len(solver.groups) == 1 and solver.dtype == np.result_type(matrix.dtype, float)
        dense = matrix.toarray()
        real = rng.standard_normal((model.size, 5))
        for rhs in (real, real + 1j * rng.standard_normal(real.shape)):
            ref = np.linalg.solve(dense, rhs)
            got = solver.solve(rhs)
            assert np.linalg.norm(got - ref) / np.linalg.norm(ref) < 1e-12, name
            vector = solver.solve(rhs[:, 2])
            assert vector.shape == (model.size,)
            assert np.linalg.norm(vector - ref[:, 2]) / np.linalg.norm(ref[:, 2]) < 1e-12, name


def test_complex_border_with_real_blocks():
    """A symmetry class of theory §11 has a complex border but real membrane blocks: those are
    factored in real arithmetic. Reference: the dense solve, tolerance 1e-12 as above (observed
    below 1e-15); the matrix is S with its border rows and columns rotated by the phase i."""
    model = _model(2, 4)
    border, blocks = _partition(model.dofs)
    S = sp.lil_matrix(_matrices(model)["S"].astype(complex))
    S[border, :] = S[border, :] * 1j
    S[:, border] = S[:, border] * -1j
    S = sp.csr_matrix(S)
    solver = BorderedSolver(S, border, blocks)
    assert solver.packed[3 + 3].dtype == np.float64  # l_val: a real factor
    rhs = np.random.default_rng(5).standard_normal((model.size, 2)) + 0j
    ref = np.linalg.solve(S.toarray(), rhs)
    assert np.linalg.norm(solver.solve(rhs) - ref) / np.linalg.norm(ref) < 1e-12


def test_unequal_blocks_get_their_own_factor():
    """Reference: the dense solve. Changing one entry of quadrant 2's block leaves the other
    three sharing a factor and the solve exact (1e-12 as above)."""
    model = _model(2, 4)
    border, blocks = _partition(model.dofs)
    S = sp.lil_matrix(_matrices(model)["S"])
    i = blocks[2][3]
    S[i, i] = S[i, i] * 1.5
    S = sp.csr_matrix(S)
    solver = BorderedSolver(S, border, blocks)
    assert sorted(solver.groups) == [[0, 1, 3], [2]]
    rhs = np.random.default_rng(6).standard_normal(model.size)
    ref = np.linalg.solve(S.toarray(), rhs)
    assert np.linalg.norm(solver.solve(rhs) - ref) / np.linalg.norm(ref) < 1e-12


def test_refactored_and_operators():
    """``refactored`` on another matrix of the same pattern (S at another length) gives the
    same solution as a new solver, bit for bit (the same operations); ``matvec`` is the matrix
    product and ``inverse_operator`` applies the solve (references: the matrix itself, and
    the solve, to rounding 1e-12)."""
    model = _model(2, 4)
    border, blocks = _partition(model.dofs)
    first = BorderedSolver(_matrices(model)["S"], border, blocks)
    M, G, K = model.matrices(13.0, 0.2, 0.0)
    other = sp.csr_matrix(M + 0.5e-3 * G + 0.25e-6 * K)
    rhs = np.random.default_rng(7).standard_normal((model.size, 3))
    again = first.refactored(other)
    fresh = BorderedSolver(other, border, blocks)
    np.testing.assert_array_equal(again.solve(rhs), fresh.solve(rhs))
    np.testing.assert_allclose(again.matvec(rhs), other @ rhs, rtol=0, atol=0)
    op = again.inverse_operator()
    x = op @ rhs
    assert np.linalg.norm(other @ x - rhs) / np.linalg.norm(rhs) < 1e-12
    assert op.shape == other.shape and op.dtype == np.float64


def test_a_cached_layout_is_reused_only_for_its_pattern_and_partition():
    """A second solver of a matrix with the pattern of one factored before (the frozen solve's
    classes at every shift) reuses its layout, and solves exactly as a solver laid out anew
    (the same operations: bit for bit); another partition of that pattern is checked anew,
    so that a wrong one is still refused."""
    model = _model(2, 4)
    border, blocks = _partition(model.dofs)
    S = sp.csr_matrix(_matrices(model)["S"])
    first = BorderedSolver(S, border, blocks)
    twin = sp.csr_matrix((2.0 * S.data, S.indices.copy(), S.indptr.copy()), shape=S.shape)
    again = BorderedSolver(twin, border, blocks)
    assert again._layout is first._layout
    fresh = BorderedSolver(twin, border, blocks, _layout=_ArrowLayout(twin, border, blocks))
    rhs = np.random.default_rng(8).standard_normal(model.size)
    np.testing.assert_array_equal(again.solve(rhs), fresh.solve(rhs))
    merged = [np.concatenate(blocks[:2]), *blocks[2:]]
    assert BorderedSolver(twin, border, merged)._layout is not first._layout
    with pytest.raises(NotBorderedError):
        BorderedSolver(twin, border[1:], blocks)


def test_the_class_matrices_on_one_pattern_are_the_sums_of_their_fourier_blocks():
    """Reference: Σ cᵢ Uᵢ of the Fourier blocks of the constants (theory §11) summed as sparse
    matrices, for each class of the full sail (P2, N = 4) at the frozen point 100 m, 0.7 m/s:
    the class matrices assembled on one pattern (one product of the coefficients with the
    blocks' data) agree to rounding (observed 1.5e-16 of the largest entry; tolerance 1e-14)
    and share that pattern."""
    fe = frozen_model(_model(2, 4))
    symmetry, classes = sailsim.stability.sparse._sparse_cyclic(fe)
    args = (symmetry.permutation, symmetry.sectors, CIRCULANT_RTOL)
    stacks = cyclic_blocks(fe.constants.stack, *args)
    gyros = cyclic_blocks(fe.gyroscopic_constants(), *args)
    c_m, c_g, c_k = fe.coefficients(100.0, 0.7, 0.0)
    assemble = sailsim.stability.sparse._class_matrices
    for (pattern, stack, gyro), ref_stack, ref_gyro in zip(classes, stacks, gyros, strict=True):
        for data, ref, coefficients in (
            (stack, ref_stack, c_m),
            (gyro, ref_gyro, c_g),
            (stack, ref_stack, c_k),
        ):
            matrix = assemble(pattern, data, coefficients)
            expected = sum(c * u for c, u in zip(coefficients, ref, strict=True)).toarray()
            np.testing.assert_array_equal(matrix.indptr, pattern[0])
            np.testing.assert_array_equal(matrix.indices, pattern[1])
            scale = np.abs(expected).max()
            assert np.abs(matrix.toarray() - expected).max() <= 1e-14 * scale


def test_a_matrix_that_is_not_an_arrow_is_refused():
    """Two coupled blocks, an unknown in no set, and overlapping sets are each refused with
    NotBorderedError (the callers then factor the whole matrix)."""
    model = _model(1, 4)
    border, blocks = _partition(model.dofs)
    S = sp.lil_matrix(_matrices(model)["S"])
    S[blocks[0][0], blocks[1][0]] = 1.0
    with pytest.raises(NotBorderedError, match="couple two different blocks"):
        BorderedSolver(sp.csr_matrix(S), border, blocks)
    S = _matrices(model)["S"]
    with pytest.raises(NotBorderedError, match="in no block"):
        BorderedSolver(S, border, blocks[:-1])
    with pytest.raises(NotBorderedError, match="overlap"):
        BorderedSolver(S, border, [*blocks, border[:1]])


@pytest.mark.parametrize("layout", [FULL_SAIL, SINGLE_QUADRANT], ids=lambda x: x.name)
def test_the_partitions_of_a_model_and_of_its_symmetry_classes(layout):
    """arrow_partition is the boom coordinates and each quadrant's membrane coordinates, and
    every constant of a finite-element model is an arrow in it; every Fourier block of the
    symmetric sail (theory §11) is an arrow in ``CyclicSymmetry.class_partition`` (one boom's
    n_B coordinates, one membrane block)."""
    model = _model(2, 4, layout)
    border, blocks = arrow_partition(model.dofs)
    n_border = len(layout.booms) * model.boom_modes
    np.testing.assert_array_equal(border, np.arange(n_border))
    np.testing.assert_array_equal(np.concatenate(blocks), np.arange(n_border, model.size))
    assert len(blocks) == len(layout.quadrants)
    for constant in model.constants.stack:
        check_arrow(constant, border, blocks)
    symmetry = sail_cyclic_symmetry(model.layout, model.boom_modes, model.membrane_modes)
    if symmetry is None:
        return
    part = symmetry.class_partition()
    classes = cyclic_blocks(
        model.constants.stack, symmetry.permutation, symmetry.sectors, CIRCULANT_RTOL
    )
    membrane = part[1][0]
    for k, class_matrices in enumerate(classes):
        for matrix in class_matrices:
            check_arrow(matrix, *part)
            if k == 1:  # complex class: its membrane block is real
                assert not np.any(matrix[membrane][:, membrane].toarray().imag)


def test_bordered_newmark_equals_the_c4_dense_kernel_over_the_paper_deployment():
    """Reference: the paper's 15 s deployment (10 → 15 m, cosine profile, boom a's tip at
    0.2 m) of the P2, N = 4 model densified and integrated by the C4 Fourier kernel (exact
    block elimination, theory §11) at Δt = 5 ms. The sparse Newmark (bordered LU of a reference
    step, GCR to a residual of 1e-13 per step) solves the same 3000 steps: the histories of q
    agree to 1e-10 of their largest value (observed 1e-12)."""
    conf = sailsim.load_preset("paper-deployment")
    profile = profile_from_config(conf.deployment.profile)
    fe = SailModel.build(
        conf.parameters(profile.initial_length),
        membrane_basis="finite-element",
        element_order=2,
        mesh_divisions=4,
    )
    initial = initial_state_from_config(fe, conf.deployment)
    kw = dict(time_step=5e-3, output_every=20)
    dense = simulate(fe, profile, initial, method="symmetric", **kw)
    sparse = simulate(fe, profile, initial, method="sparse", **kw)
    assert dense.attrs["solver"].startswith("C4") and "bordered" in sparse.attrs["solver"]
    assert sparse.attrs["steps"] == dense.attrs["steps"] == 3000
    scale = np.abs(dense.q.values).max()
    assert np.abs(sparse.q.values - dense.q.values).max() < 1e-10 * scale


TAB2_LENGTH = 50.0 * math.sqrt(2.0)


@pytest.mark.parametrize("boom_modes", [4, 8])
def test_modes_are_unchanged_from_the_superlu_path(boom_modes, monkeypatch):
    """Reference: ``modes`` of the same model with K factored by one SuperLU (the path before
    the bordered solver, selected here by withholding the partition). Paper-validation sail at
    Tab. 2's length, P2, N = 8, the lowest 8 modes: ω² agree to 1e-10 relative (observed 8e-15)
    and the modes span the same space (the singular values of Φ_newᵀ M Φ_old, 1 for equal
    spaces; degenerate pairs make single vectors arbitrary) to 1e-10 (observed 7e-16)."""
    params = sailsim.load_preset("paper-validation").parameters()
    model = SailModel.build(
        params,
        boom_modes=boom_modes,
        membrane_basis="finite-element",
        element_order=2,
        mesh_divisions=8,
    )
    new = sailsim.modes(model, TAB2_LENGTH, 8)
    monkeypatch.setattr(sailsim.modal, "arrow_partition", lambda dofs: None)
    old = sailsim.modes(model, TAB2_LENGTH, 8)
    np.testing.assert_allclose(new.angular_frequencies**2, old.angular_frequencies**2, rtol=1e-10)
    mass = model.matrices(TAB2_LENGTH)[0]
    overlap = np.linalg.svd(new.shapes.T @ (mass @ old.shapes), compute_uv=False)
    np.testing.assert_allclose(overlap, 1.0, atol=1e-10)


@pytest.mark.parametrize("layout", [FULL_SAIL, SINGLE_QUADRANT], ids=lambda x: x.name)
@pytest.mark.parametrize("prestress", [10.0, 20000.0])
def test_frozen_eigenvalues_are_unchanged_from_the_superlu_path(layout, prestress, monkeypatch):
    """Reference: the sparse frozen solve with every shift-invert factored by one SuperLU (the
    path before the bordered solver, selected by withholding the partitions), per symmetry
    class for the full sail and on the whole model for the single quadrant. P2, N = 8,
    100 m, 0.7 m/s, unstable (10 Pa) and stable (20 kPa): the 10 rightmost eigenvalues agree
    to 1e-10 of max |λ| (observed ≤ 1e-11; ARPACK stops at 1e-10 on the Cayley values)."""
    base = frozen_model(sailsim.load_preset("paper-stability").build_model())
    fe = SailModel.build(
        base.params,
        membrane_basis="finite-element",
        element_order=2,
        mesh_divisions=8,
        layout=layout,
    )
    fe = frozen_model(fe, prestress=prestress)
    new = frozen_eigenvalues(fe, 100.0, 0.7, count=10, method="sparse").eigenvalues
    monkeypatch.setattr(sailsim.stability.sparse, "arrow_partition", lambda dofs: None)
    monkeypatch.setattr(CyclicSymmetry, "class_partition", lambda self: None)
    old = frozen_eigenvalues(fe, 100.0, 0.7, count=10, method="sparse").eigenvalues
    assert np.abs(new - old).max() < 1e-10 * np.abs(old).max()


def test_the_compiled_dense_lu_is_lapacks():
    """Reference: scipy.linalg.lu_factor (LAPACK getrf) of the same random 16 × 16 matrices.
    The compiled LU that refactors the preconditioner's Schur complement at every Newmark step
    runs the same partial-pivoting elimination: the same pivots (random entries make ties
    impossible in practice), factors equal to 1e-13 of the largest entry (observed ≤ 1e-15)
    and its solve equal to LAPACK's to 1e-12 relative; an exactly singular matrix is
    reported."""
    import scipy.linalg

    from sailsim.kernels.bordered import _dense_lu_solve, dense_lu

    rng = np.random.default_rng(7)
    for _ in range(5):
        a = rng.standard_normal((16, 16))
        lu, piv = scipy.linalg.lu_factor(a)
        mine, mine_piv = a.copy(), np.empty(16, dtype=np.int64)
        assert not dense_lu(mine, mine_piv)
        np.testing.assert_array_equal(mine_piv, piv)
        assert np.abs(mine - lu).max() < 1e-13 * np.abs(lu).max()
        b = rng.standard_normal((16, 2))
        x = b.copy()
        _dense_lu_solve(mine, mine_piv, x)
        np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-12, atol=0)
    singular = rng.standard_normal((4, 4))
    singular[:, 3] = singular[:, 0]
    singular[3] = 0.0
    assert dense_lu(singular, np.empty(4, dtype=np.int64))


@pytest.mark.parametrize("layout", [FULL_SAIL, SINGLE_QUADRANT], ids=lambda x: x.name)
def test_border_terms_rebuild_the_factored_matrix_border(layout):
    """Reference: the packed border of the BorderedSolver of S = Σ s_d U_d itself (P2, N = 4,
    the Newmark matrix's weights at L = 10 m). The per-constant terms of
    ``border_terms`` with that solver's factors must give back its rows Σ s_d R(U_d), its
    columns Σ s_d X(U_d) and its Schur complement S_BB − Σ s_d s_e Z_de exactly up to
    rounding (1e-12 of the largest entry; observed ≤ 2e-15). The shared quadrant layout of the
    step loop (one block's values, gathered for the four) must reproduce them exactly too, and
    is found for both layouts."""
    import scipy.linalg

    from sailsim.simulation.bordered_newmark import _border_terms, arrow_constants

    model = _model(2, 4, layout)
    data = arrow_constants(model.constants.stack, model.gyroscopic_constants(), model.dofs)
    coefficients = model.coefficients(np.array([10.0]), np.array([0.3]), np.array([0.1]))
    w_m, w_g, w_k = data.weights(*coefficients)
    weights = w_m[0] + 0.5e-3 * w_g[0] + 0.25e-6 * w_k[0]
    solver = BorderedSolver(data.assemble(weights), data.border, data.blocks)
    unit = [data.assemble(np.eye(data.count)[d]) for d in data.local]
    r_val, x_val, z = solver.border_terms(unit)
    packed = dict(zip(PACKED_NAMES, solver.packed, strict=True))
    s = weights[data.local]
    for got, want in ((s @ r_val, packed["r_val"]), (s @ x_val, packed["x_val"])):
        assert np.abs(got - want).max() <= 1e-12 * np.abs(want).max()
    schur = np.einsum("c,cij->ij", weights, data.bb_val) - np.einsum("k,l,klij->ij", s, s, z)
    lu, _ = scipy.linalg.lu_factor(schur)
    assert np.abs(lu - packed["schur_lu"]).max() <= 1e-12 * np.abs(packed["schur_lu"]).max()
    n = data.blocks[0].size
    r0, r_map, x0, x_map, *_ = _border_terms(solver, data, weights)
    for compact, row_of, full in ((r0, r_map, r_val), (x0, x_map, x_val)):
        assert compact.shape[1] * len(data.blocks) == full.shape[1] == row_of.size * n
        rows = compact.reshape(len(compact), -1, n)[:, row_of]
        np.testing.assert_array_equal(rows.reshape(full.shape), full)


@pytest.mark.parametrize("layout", [FULL_SAIL, SINGLE_QUADRANT], ids=lambda x: x.name)
def test_one_reference_serves_a_whole_deployment(layout, monkeypatch):
    """Reference: the measurements of the preconditioner in sailsim.simulation.bordered_newmark
    (the reference's quadrant blocks scaled by α, the step's own border). Over the first 2000
    steps of the paper deployment (P2, N = 4, Δt = 1 ms, 2 s, the cosine profile from rest) one
    factorization serves every step (observed 1; bound 2; the whole stale reference needed 14
    here), at no more than the three solves a step of the old scheme (observed 2.9), and the
    history equals the dense Newmark of the same model to 1e-10 of its largest value (observed
    1e-12), the tolerance of the C4 comparison above."""
    conf = sailsim.load_preset("paper-deployment")
    profile = profile_from_config(conf.deployment.profile)
    fe = _model(2, 4, layout)
    initial = initial_state_from_config(fe, conf.deployment)
    kw = dict(time_step=1e-3, duration=2.0, output_every=25)
    import sailsim.simulation.bordered_newmark as bordered_newmark

    states = []
    original = bordered_newmark.newmark_bordered

    def recording(*args):
        states.append(args[-1])
        return original(*args)

    monkeypatch.setattr(bordered_newmark, "newmark_bordered", recording)
    dense = simulate(fe, profile, initial, method="dense", **kw)
    sparse = simulate(fe, profile, initial, method="sparse", **kw)
    assert "bordered" in sparse.attrs["solver"]
    state = states[-1]
    assert all(s is state for s in states) and state["steps"] == 2000
    assert state["factorizations"] <= 2
    assert state["sweeps"] <= 3 * state["steps"]
    scale = np.abs(dense.q.values).max()
    assert np.abs(sparse.q.values - dense.q.values).max() < 1e-10 * scale
