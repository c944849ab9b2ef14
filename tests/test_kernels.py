"""Kernel normalisation and the two moment identities of docs/method.md, summed on a lattice (2-D and 3-D)."""

import numpy as np
import pytest
import taichi as ti

from taichi_sph.kernels import Q_MAX, SmoothingKernel


def evaluate(kernel: SmoothingKernel, r: np.ndarray):
    out = ti.ndarray(ti.f64, (2, len(r)))

    @ti.kernel
    def fill(r: ti.types.ndarray(), out: ti.types.ndarray()):
        for k in range(r.shape[0]):
            out[0, k] = kernel.W(r[k])
            out[1, k] = kernel.F(r[k])

    fill(r, out)
    w, f = out.to_numpy()
    return w, f


def lattice_offsets(dim: int, dx: float, reach: float) -> np.ndarray:
    m = int(np.ceil(reach / dx)) + 1
    ax = np.arange(-m, m + 1) * dx
    return np.stack(np.meshgrid(*([ax] * dim), indexing="ij"), -1).reshape(-1, dim)


def moment_errors(kind: str, dim: int, h_over_dx: float):
    """Largest errors of sum V W = 1, sum V x_i x_j F = delta_ij and
    sum V x_i x_j x_k x_l F / r^2 = (d_ij d_kl + d_ik d_jl + d_il d_jk) / (n + 2) on a square lattice."""
    dx = 0.1
    kernel = SmoothingKernel(kind, dim, h_over_dx * dx)
    x = lattice_offsets(dim, dx, kernel.support)
    r = np.linalg.norm(x, axis=1)
    w, f = evaluate(kernel, r)
    vol = dx**dim
    second = np.einsum("ki,kj,k->ij", x, x, f) * vol
    r2 = np.where(r > 0, r**2, 1.0)
    fourth = np.einsum("ki,kj,kl,km,k->ijlm", x, x, x, x, f / r2) * vol
    d = np.eye(dim)
    exact = (np.einsum("ij,lm->ijlm", d, d) + np.einsum("il,jm->ijlm", d, d) + np.einsum("im,jl->ijlm", d, d)) / (
        dim + 2
    )
    return abs(np.sum(w) * vol - 1.0), np.abs(second - d).max(), np.abs(fourth - exact).max()


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("kind", sorted(Q_MAX))
def test_normalisation_and_moments(taichi_cpu, kind, dim):
    # the lattice sums converge to the integrals as h/dx grows; at h = 4 dx all three are within 1e-3
    errors = moment_errors(kind, dim, 4.0)
    assert max(errors) < 1e-3, errors
    coarse = moment_errors(kind, dim, 2.0)
    assert errors[2] < coarse[2]  # the fourth moment (the hardest) improves with resolution


@pytest.mark.parametrize("kind", sorted(Q_MAX))
def test_F_is_minus_dWdr_over_r(taichi_cpu, kind):
    kernel = SmoothingKernel(kind, 2, 1.0)
    r = np.linspace(0.05, kernel.support - 0.05, 200)
    eps = 1e-6
    w_plus, _ = evaluate(kernel, r + eps)
    w_minus, _ = evaluate(kernel, r - eps)
    _, f = evaluate(kernel, r)
    assert np.allclose(-(w_plus - w_minus) / (2 * eps) / r, f, rtol=1e-5, atol=1e-8)
    w_out, f_out = evaluate(kernel, np.array([kernel.support, kernel.support * 1.5]))
    assert np.all(w_out == 0) and np.all(f_out == 0)
