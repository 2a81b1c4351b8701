"""The words every module shares: case status, contact regimes, motion labels.

Defined once here; the solver, tables, figures, claims and report import them.
"""
STATUS = ("ok", "not converged", "failed")
REGIMES = ("no-contact", "no-impact", "single-sided", "double-sided")
UNCLASSIFIED = "unclassified"
NON_PERIODIC_MOTIONS = ("quasi-periodic", "chaotic")
STEADY_METHODS = ("shooting", "integration")


def periodic_motion(period: int) -> str:
    """The motion label of a period-k orbit."""
    return f"period-{period}"
