"""Vandermonde with Arnoldi: a real-orthogonal polynomial basis on complex points.

The columns 1, x, ..., x^K of a Vandermonde matrix on points x_k spread over
many decades are nearly parallel (condition numbers grow like 10^K). The
Arnoldi process (Brubeck, Nakatsukasa and Trefethen, "Vandermonde with
Arnoldi", SIAM Review 63 (2021)) builds instead an orthonormal basis of the
same space by the three-term-like recurrence
h_{k+1,k} q_{k+1} = x q_k - sum_j h_{jk} q_j. Here the coefficients must be
real (a real-coefficient polynomial in x = (j omega / omega_c)^q), so the
inner product is the real one, <u, v> = Re sum conj(u_k) v_k, i.e. the
Euclidean product of the stacked [Re; Im] vectors: the real span of
q_0..q_K equals the real span of 1, x, ..., x^K.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._typing import ComplexArray, FloatArray

__all__ = ["ArnoldiBasis"]


@dataclass(frozen=True)
class ArnoldiBasis:
    """Orthonormal basis of real polynomials of degree <= K on points x."""

    q: ComplexArray  # (M, K+1), columns with sum |q_k|^2 = M
    h: FloatArray  # (K+2, K+1) Hessenberg recurrence

    @classmethod
    def build(cls, x: ComplexArray, degree: int) -> ArnoldiBasis:
        m = x.shape[0]
        q = np.zeros((m, degree + 1), dtype=complex)
        h = np.zeros((degree + 2, degree + 1))
        q[:, 0] = 1.0
        for k in range(degree):
            v = x * q[:, k]
            for _ in range(2):  # classical Gram-Schmidt twice
                c = np.real(q[:, : k + 1].conj().T @ v) / m
                v = v - q[:, : k + 1] @ c
                h[: k + 1, k] += c
            nv = float(np.linalg.norm(v)) / np.sqrt(m)
            h[k + 1, k] = nv
            q[:, k + 1] = v / nv if nv > 0 else 0.0
        return cls(q, h)

    @property
    def degree(self) -> int:
        return int(self.q.shape[1]) - 1

    def monomials(self) -> FloatArray:
        """(K+1, K+1) matrix P: column k = ascending monomial coefficients of q_k."""
        k1 = self.degree + 1
        p = np.zeros((k1, k1))
        p[0, 0] = 1.0
        for k in range(k1 - 1):
            v = np.zeros(k1)
            v[1:] = p[:-1, k]  # x * q_k
            v -= p[:, : k + 1] @ self.h[: k + 1, k]
            hk = self.h[k + 1, k]
            p[:, k + 1] = v / hk if hk > 0 else 0.0
        return p
