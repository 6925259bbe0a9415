"""The paper's own values as the chapters quote them, from :mod:`liqdem.paper` (Table 1 and §2), each to
the precision the paper gives it: void ratios to three decimals, the frictions to two (0.12 / 0.18 / 0.20),
pressures in kPa, the cycle of initial liquefaction as an ordinal.
"""

from __future__ import annotations

from ..paper import LIQUEFACTION_CYCLE, SAMPLES, TABLE1
from .tables import Plain

E = {"UC1": TABLE1.void_ratio_uc1, "UC2": TABLE1.void_ratio_uc2, "UC3": TABLE1.void_ratio_uc3}
"""The paper's void ratio before shear of each sample."""
MU = {"UC1": TABLE1.mu_prep_uc1, "UC2": TABLE1.mu_prep_uc2, "UC3": TABLE1.mu_prep_uc3}
"""The paper's μ_prep of each sample."""


def e_text(e: float) -> str:
    """A void ratio as the paper gives it: three decimals."""
    return f"{e:.3f}"


def mu_text(mu: float) -> str:
    """A friction coefficient as the paper gives it: two decimals (0.20, not 0.2)."""
    return f"{mu:.2f}"


def kpa(pa: float) -> str:
    """A stress (Pa) in kPa, as few digits as it needs (20, 100, 60)."""
    return f"{pa / 1e3:g}"


def ordinal(n: int) -> str:
    """9 → '9th', 1 → '1st', 12 → '12th'."""
    suffix = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"


def values() -> dict:
    """The paper's values by glue name: ``paper_e_<s>`` and ``paper_mu_<s>`` per sample; ``paper_e_all`` and
    ``paper_mu_all`` ("a / b / c" in the order UC1, UC2, UC3) and ``paper_mu_list`` ("a, b and c");
    ``paper_mu_final`` (the friction of the shear), ``paper_p_low``, ``paper_p0`` and ``paper_q_amp`` (kPa),
    ``paper_csr`` (q_amp / (2 p′0)), ``paper_nl`` and ``paper_nl_n`` (the cycle of initial liquefaction, '9th'
    and '9'), ``paper_mu_r`` (the rolling resistance coefficient, '12') and ``paper_damping`` (local damping);
    ``paper_d50``, ``paper_d_min`` and ``paper_d_max`` (mm) and ``paper_d_mid``, the median (mm) of a
    distribution uniform in number between the smallest and the largest diameter."""
    out = {}
    for s in SAMPLES:
        out[f"paper_e_{s}"] = Plain(e_text(E[s]))
        out[f"paper_mu_{s}"] = Plain(mu_text(MU[s]))
    mus = [mu_text(MU[s]) for s in SAMPLES]
    out.update(paper_e_all=Plain(" / ".join(e_text(E[s]) for s in SAMPLES)), paper_mu_all=Plain(" / ".join(mus)),
               paper_mu_list=Plain(", ".join(mus[:-1]) + " and " + mus[-1]), paper_mu_final=Plain(mu_text(TABLE1.friction)),
               paper_p_low=Plain(kpa(TABLE1.p_low)), paper_p0=Plain(kpa(TABLE1.p0)),
               paper_q_amp=Plain(kpa(TABLE1.q_amplitude)), paper_csr=Plain(f"{TABLE1.q_amplitude / (2 * TABLE1.p0):g}"),
               paper_nl=Plain(ordinal(LIQUEFACTION_CYCLE)), paper_nl_n=Plain(str(LIQUEFACTION_CYCLE)),
               paper_mu_r=Plain(f"{TABLE1.rolling_resistance_coefficient:g}"), paper_damping=Plain(f"{TABLE1.local_damping:g}"),
               paper_d50=Plain(f"{TABLE1.d50 * 1e3:.3f}"), paper_d_min=Plain(f"{TABLE1.d_min * 1e3:.3f}"),
               paper_d_max=Plain(f"{TABLE1.d_max * 1e3:.3f}"),
               paper_d_mid=Plain(f"{(TABLE1.d_min + TABLE1.d_max) / 2 * 1e3:.3f}"))
    return out
