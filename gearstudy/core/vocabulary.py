"""The words every module shares: case status, contact regimes, motion labels.

Defined once here; the solver, tables, figures, claims and report import them.
"""
STATUS = ("ok", "not converged", "failed")
REGIMES = ("no-contact", "no-impact", "single-sided", "double-sided")  # also the legend order
REGIME_LABELS = {"no-contact": "no contact", "no-impact": "no impact",
                 "single-sided": "single-sided impact", "double-sided": "double-sided impact"}
REGIME_ABBR = {"no-contact": "NC", "no-impact": "NI", "single-sided": "SS", "double-sided": "DS"}
UNCLASSIFIED = "unclassified"
NON_PERIODIC_MOTIONS = ("quasi-periodic", "chaotic")
STEADY_METHODS = ("shooting", "integration")


def periodic_motion(period: int) -> str:
    """The motion label of a period-k orbit."""
    return f"period-{period}"
