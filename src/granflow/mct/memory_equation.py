"""The problem the time-doubling solver solves: a damped second-order memory equation per wavenumber.

    A_q(t) Phi_q''(t) + B_q(t) Phi_q'(t) + W_q(t) Phi_q(t) + int_0^t m_q(t - t') Phi_q'(t') dt' = 0,
    Phi_q(0) = phi0_q,  Phi_q'(0) = 0   (docs/physics.md §6),

with the memory kernel a functional ``m(t) = kernel(Phi(t), t)`` (:class:`Kernel`), and the interface of a
discretisation of the memory integral other than the convolution sums (:class:`MemoryHistory`, the
two-time kernel of GITT).  The solver is :mod:`.timedoubling`, its result :mod:`.solution`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Protocol

import numpy as np

__all__ = ["Kernel", "Coefficients", "MemoryEquation", "MemoryHistory"]


class Kernel(Protocol):
    """A memory kernel ``m = kernel(phi, t)``: a 1-d array of length M for the correlator ``phi`` at time ``t``.

    Time enters explicitly, so a sheared (advected) kernel plugs into the same solver.  A kernel may also
    offer ``at_time(t)``, returning ``phi -> kernel(phi, t)`` with its time-dependent parts evaluated once;
    the solver then uses it for the 1-3 iterations at each t (:meth:`GranularMCTKernel.at_time`).
    """

    def __call__(self, phi: np.ndarray, t: float) -> np.ndarray: ...


Coefficients = Callable[[float], tuple[np.ndarray, np.ndarray, np.ndarray]]


@dataclass
class MemoryEquation:
    """``A Phi'' + B Phi' + W Phi + int_0^t m(t-t') Phi'(t') dt' = 0`` (docs/physics.md §6).

    Parameters
    ----------
    A, B, W : array_like, shape (M,) or scalar
        Constant coefficients (``A = 0`` gives first-order, Brownian-type dynamics; then ``B > 0``).
    kernel : Kernel
        Memory functional ``m(phi, t)``.
    phi0 : array_like, optional
        Initial value ``Phi(0)`` (default 1); ``Phi'(0) = 0``.
    coefficients : callable, optional
        ``coefficients(t) -> (A, B, W)`` for time-dependent coefficients; overrides A, B, W at t > 0
        (A, B, W still give the t = 0 values for the short-time start).
    decay_components : callable, optional
        ``decay_components(t) -> bool mask`` of the components whose decay below
        ``SolverSettings.decay_threshold`` at a block end (time t) stops the solve early; default: all.
        For a caller that reads only some components after time t (the sheared stress integrals read the
        correlators at advected wavenumbers, :func:`granflow.gitt.correlators.read_by_stress`).
    """

    A: np.ndarray
    B: np.ndarray
    W: np.ndarray
    kernel: Kernel
    phi0: np.ndarray | float = 1.0
    coefficients: Coefficients | None = None
    decay_components: Callable[[float], np.ndarray] | None = None

    def decayed(self, phi: np.ndarray, t: float, threshold: float) -> bool:
        """Whether every component of ``phi`` (at time t) that :attr:`decay_components` selects is below ``threshold``."""
        mask = slice(None) if self.decay_components is None else self.decay_components(t)
        return bool(np.all(np.abs(phi[mask]) < threshold))

    def __post_init__(self):
        a, b, w, p0 = np.broadcast_arrays(*(np.atleast_1d(np.asarray(x, dtype=float))
                                            for x in (self.A, self.B, self.W, self.phi0)))
        self.A, self.B, self.W, self.phi0 = (np.array(x) for x in (a, b, w, p0))
        if np.any(self.A < 0) or np.any(self.B < 0) or np.any((self.A == 0) & (self.B == 0)):
            raise ValueError("need A >= 0, B >= 0 and A + B > 0 for every component")

    @property
    def size(self) -> int:
        return self.A.size

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The coefficients (A, B, W) at time t."""
        if self.coefficients is None:
            return self.A, self.B, self.W
        a, b, w = self.coefficients(t)
        return tuple(np.broadcast_to(np.asarray(x, dtype=float), self.A.shape) for x in (a, b, w))


class MemoryHistory(Protocol):
    """A discretisation of the memory integral other than the convolution sums (e.g. a two-time kernel).

    The solver keeps its grid, start-up, iteration and decimation; a history is told about each step:

    * ``start(block, h, n)`` after the ``n`` short-time points are filled (``block.m`` holds ``eq.kernel``);
    * ``prepare(block, i, t, c, w) -> (rhs, den, cm, x, kern)``: the implicit equation
      ``Phi_i = (cm kern(Phi_i) + rhs) / den``, a first iterate ``x`` and the frozen kernel, for the
      stencil rows ``c`` (M, 4) of ``A Phi'' + B Phi'`` and W at t (:mod:`.stencils`);
    * ``accept(block, i)`` once ``Phi_i`` has converged (``block.m[i]`` holds ``kern(Phi_i)``); it must set
      the moments of cell i (the convolution solver calls ``block.set_moments(i)`` here);
    * ``decimate(block, h)`` after the grid was halved, with the new step h.
    """

    def start(self, block, h: float, n: int) -> None: ...

    def prepare(self, block, i: int, t: float, c: np.ndarray, w: np.ndarray): ...

    def accept(self, block, i: int) -> None: ...

    def decimate(self, block, h: float) -> None: ...
