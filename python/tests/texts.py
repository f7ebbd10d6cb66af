"""Scenario texts the tests share: the paper's two absorbers, fixed-points designs."""

# The paper's pendulum on mode 1 (μ1 = 0.12) and spring-mass on mode 2 (μ2 = 0.052).
PAPER_ABSORBERS = """
[[absorbers]]
kind = "pendulum"
floor = 2
mode = 1
mass_ratio = 0.12
tuning = "fixed-points"
[[absorbers]]
kind = "spring-mass"
floor = 2
mode = 2
mass_ratio = 0.052
tuning = "fixed-points"
"""

# Both built-in records, nonlinear pendulum.
BOTH_RECORDS = """
[[records]]
file = "elcentro"
[[records]]
file = "kobe"
[analysis]
equations = "nonlinear"
"""


def lines_sweep(name, points, design="fixed-points"):
    """The paper's case swept along both mass-ratio lines (1x to 4x, `points` each) under both
    records."""
    return (
        f'name = "{name}"\n'
        + PAPER_ABSORBERS
        + BOTH_RECORDS
        + "[sweep]\n"
        + f"mu1 = {{ start = 0.12, stop = 0.48, count = {points} }}\n"
        + f"mu2 = {{ start = 0.052, stop = 0.208, count = {points} }}\n"
        + f'mode = "lines"\ndesigns = ["{design}"]\n'
    )
