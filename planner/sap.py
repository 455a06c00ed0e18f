"""Speed adjustment parameter (SAP) iteration: Ma eqs. 1-8.

The SAP scales a nominal speed profile, ``GndSpd = GS_nom / (1 - SAP)`` (eq. 5), between the
bounds of eq. 6. The required SAP is found by Newton's method on ``ETA(SAP) = STA`` (eqs. 1-2)
with the derivative of eq. 4 / eq. 7 supplied by the trajectory generator, safeguarded by
bisection: every evaluated point shrinks a bracket inside ``[SAP_min, SAP_max]`` and a Newton
step that leaves the bracket is replaced by its midpoint, so the iteration always converges when
the STA lies inside the ETA window.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class SapResult:
    """Outcome of the SAP iteration (scipy-style: not converging is a result, not an error).

    ``sap`` [-] the final parameter, ``eta`` [s, same origin as the STA] its predicted time,
    ``time_error`` [s] = ETA - STA (Ma eq. 2), ``nit`` the number of SAP updates made (0 when
    the starting SAP already met the tolerance), ``history`` the (SAP, ETA) pairs evaluated.
    """

    success: bool
    message: str
    nit: int
    sap: float
    eta: float
    time_error: float
    sap_min: float
    sap_max: float
    history: tuple[tuple[float, float], ...]


EtaFunction = Callable[[float], tuple[float, float]]
"""``sap -> (ETA [s], dETA/dSAP [s])``; ETA must not increase with the SAP."""


def solve_sap(
    eta_of: EtaFunction,
    sta: float,
    sap_min: float,
    sap_max: float,
    *,
    tolerance: float = 1.0,
    max_iter: int = 20,
    sap0: float = 0.0,
    eta_at_bounds: tuple[float, float] | None = None,
) -> SapResult:
    """Find the SAP whose ETA meets ``sta`` within ``tolerance`` [s] (Ma eqs. 1-8).

    ``eta_of`` returns the ETA [s] and its derivative [s per unit SAP] (eq. 4; eq. 7 in still
    air); ``sap_min`` <= ``sap0`` <= ``sap_max`` [-] are the bounds of eq. 6. The Newton update
    is ``SAPChange = -TimeError / (dETA/dSAP)`` (eq. 2, = eq. 8 with eq. 7). When the caller
    already knows ``eta_at_bounds`` = (ETA(SAP_min), ETA(SAP_max)) [s] - the ETA window - an
    STA outside it fails at once and the bracket needs no evaluation of the bounds.

    Returns a :class:`SapResult`; ``success`` is False when the STA lies outside the window
    (the SAP stops at the nearer bound) or ``max_iter`` is exhausted.
    """
    if not sap_min <= sap_max:
        raise ValueError(f"sap_min {sap_min} > sap_max {sap_max}")
    if tolerance <= 0.0:
        raise ValueError("tolerance must be positive")
    history: list[tuple[float, float]] = []
    nit = 0

    def result(success: bool, message: str, s: float, e: float) -> SapResult:
        return SapResult(
            success=success,
            message=message,
            nit=nit,
            sap=s,
            eta=e,
            time_error=e - sta,
            sap_min=sap_min,
            sap_max=sap_max,
            history=tuple(history),
        )

    # Bracket [lo, hi] with err(lo) >= 0 >= err(hi) (ETA decreases with the SAP); errors at
    # the ends are None until evaluated.
    lo, hi = sap_min, sap_max
    err_lo: float | None = None
    err_hi: float | None = None
    if eta_at_bounds is not None:
        late, early = eta_at_bounds
        if sta > late + tolerance:
            return result(False, "STA later than the latest achievable time", sap_min, late)
        if sta < early - tolerance:
            return result(False, "STA earlier than the earliest achievable time", sap_max, early)
        err_lo, err_hi = late - sta, early - sta
    sap = min(max(sap0, sap_min), sap_max)
    while True:
        eta, deriv = eta_of(sap)
        history.append((sap, eta))
        err = eta - sta
        if abs(err) <= tolerance:
            return result(True, "converged", sap, eta)
        if err > 0.0:
            if sap >= sap_max:
                return result(False, "STA earlier than the earliest achievable time", sap, eta)
            lo, err_lo = sap, err
        else:
            if sap <= sap_min:
                return result(False, "STA later than the latest achievable time", sap, eta)
            hi, err_hi = sap, err
        if nit >= max_iter:
            return result(False, f"no convergence in {max_iter} iterations", sap, eta)
        new = sap - err / deriv if deriv < 0.0 else float("nan")
        if not lo < new < hi:
            # Newton left the bracket (or the derivative vanished where the profile is
            # clipped at its bounds): an unevaluated bound is tried first, then the secant
            # through the bracket's ends (false position), else the midpoint.
            if err_hi is None:
                new = sap_max
            elif err_lo is None:
                new = sap_min
            elif err_lo > err_hi:
                new = lo + err_lo * (hi - lo) / (err_lo - err_hi)
                if not lo < new < hi:
                    new = 0.5 * (lo + hi)
            else:
                new = 0.5 * (lo + hi)
        nit += 1
        sap = new
