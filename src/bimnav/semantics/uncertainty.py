"""Uncertainty of a danger coefficient: the rules as a Beta prior, LLM samples as observations.

The rules' value ``m`` and credible interval ``[low, high]`` (or, when the rules give none, a
width by how sure the match was: :data:`PRIOR_WIDTH`) become a Beta(a, b) with mean ``m`` and
the standard deviation of a normal with that 90 % interval: ``kappa = m (1 - m) / sd**2 - 1``,
``a = m kappa``, ``b = (1 - m) kappa`` (``kappa`` in [:data:`MIN_CONCENTRATION`,
:data:`MAX_CONCENTRATION`]). Each LLM sample ``x`` in [0, 1] is :data:`SAMPLE_WEIGHT`
pseudo-observations: ``a += w x``, ``b += w (1 - x)``. The posterior gives the mean, a 90 %
credible interval (5 % and 95 % quantiles) and, with :func:`risk_value`, the coefficient the
field uses:

``mean``     the posterior mean (with the rules alone: the rules' value itself);
``q90``      the 90 % quantile (an upper bound that holds with 90 % belief);
``cvar0.9``  the conditional value at risk at 0.9: the mean of the upper 10 % tail,
             ``E[X | X >= q90] = mean * (1 - I_q90(a + 1, b)) / 0.1``.

``agreement`` of the samples is ``1 - 2 * std`` (population standard deviation; 1: all equal,
0: half at 0 and half at 1).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from scipy import special, stats

RISKS = ("mean", "q90", "cvar0.9")
CREDIBLE = 0.90
SAMPLE_WEIGHT = 4.0
MIN_CONCENTRATION = 2.0
MAX_CONCENTRATION = 200.0
# width of the rules' 90 % interval when they give none, by how the value was found
PRIOR_WIDTH = {"exact": 0.2, "fuzzy": 0.3, "class": 0.4, "unknown": 0.6}
DEFAULT_PRIOR_WIDTH = 0.4
_Z90 = 1.6448536269514722  # normal quantile of 0.95


@dataclass(frozen=True)
class Posterior:
    """A Beta(a, b) belief about one family's danger and the samples behind it."""

    a: float
    b: float
    samples: int = 0
    agreement: float | None = None

    @property
    def mean(self) -> float:
        return self.a / (self.a + self.b)

    def quantile(self, q: float) -> float:
        return float(stats.beta.ppf(q, self.a, self.b))

    @property
    def interval(self) -> tuple[float, float]:
        """The central 90 % credible interval."""
        tail = (1.0 - CREDIBLE) / 2
        return self.quantile(tail), self.quantile(1.0 - tail)

    def cvar(self, level: float = 0.9) -> float:
        """Mean of the distribution above its ``level`` quantile."""
        q = self.quantile(level)
        return float(self.mean * (1.0 - special.betainc(self.a + 1.0, self.b, q)) / (1.0 - level))


def beta_from_interval(mean: float, low: float | None = None, high: float | None = None,
                       width: float = DEFAULT_PRIOR_WIDTH) -> tuple[float, float]:
    """Beta parameters with mean ``mean`` and about ``[low, high]`` (else ``width``) as 90 % interval.

    >>> a, b = beta_from_interval(0.9, 0.8, 1.0)
    >>> round(a / (a + b), 3), a > b
    (0.9, True)
    """
    m = min(0.98, max(0.02, float(mean)))
    w = (high - low) if (low is not None and high is not None and high >= low) else width
    sd = max(w, 0.02) / (2 * _Z90)
    kappa = min(MAX_CONCENTRATION, max(MIN_CONCENTRATION, m * (1 - m) / sd ** 2 - 1))
    return m * kappa, (1 - m) * kappa


def agreement(values: Sequence[float]) -> float | None:
    """How much samples agree: ``1 - 2 * std``, in [0, 1]; None for fewer than two.

    >>> agreement([0.8, 0.8, 0.8]), agreement([0.0, 1.0]), agreement([0.5])
    (1.0, 0.0, None)
    """
    if len(values) < 2:
        return None
    mu = sum(values) / len(values)
    sd = math.sqrt(sum((v - mu) ** 2 for v in values) / len(values))
    return round(min(1.0, max(0.0, 1.0 - 2.0 * sd)), 6)


def fuse(mean: float, low: float | None, high: float | None, evidence: str | None,
         samples: Sequence[float] = (), weight: float = SAMPLE_WEIGHT) -> Posterior:
    """The posterior of a rules prior (value, interval or evidence) and LLM samples.

    >>> p = fuse(0.5, 0.3, 0.7, "exact", [0.9, 0.9, 0.9, 0.9, 0.9])
    >>> 0.5 < round(p.mean, 2) < 0.9, p.samples, p.agreement
    (True, 5, 1.0)
    """
    a, b = beta_from_interval(mean, low, high, PRIOR_WIDTH.get(evidence or "", DEFAULT_PRIOR_WIDTH))
    xs = [min(1.0, max(0.0, float(x))) for x in samples]
    for x in xs:
        a += weight * x
        b += weight * (1.0 - x)
    return Posterior(a=a, b=b, samples=len(xs), agreement=agreement(xs))


def risk_value(posterior: Posterior, risk: str) -> float:
    """The coefficient the field uses under ``risk`` (``mean``, ``q90`` or ``cvar0.9``).

    >>> p = fuse(0.5, 0.3, 0.7, "exact")
    >>> round(risk_value(p, "mean"), 3) < round(risk_value(p, "q90"), 3) < round(risk_value(p, "cvar0.9"), 3)
    True
    """
    if risk == "mean":
        return posterior.mean
    if risk == "q90":
        return posterior.quantile(0.9)
    if risk == "cvar0.9":
        return posterior.cvar(0.9)
    raise ValueError(f"unknown risk {risk!r} (use {', '.join(RISKS)})")
