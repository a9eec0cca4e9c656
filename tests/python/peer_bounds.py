"""How closely another master's run of the system must follow `cosim`'s
(test_libcosim.py, test_fmu_container.py).

Both of those masters step every FMU and then copy every output to the connected inputs
(a Jacobi scheme), so each connection, direct feedthrough included, lags one step behind
`cosim`, which settles them at the communication point (docs/model.md §6). The runs
differ most in the first 50 ms, where the torque command rises fastest, and at the
impact, where the tip bounces off the wall for a few milliseconds and the lags change
the phase of those bounces. Outside the impact window every signal must stay within
a fraction of its range over the run: REL_OF_RANGE up to START, REL_OF_RANGE_AFTER_START
after it. Each test states the figures it measured.
"""

STEP = 1e-5
STOP = 1.6
OUTPUT_INTERVAL = 1e-3
IMPACT = (1.345, 1.40)
START = 0.05
REL_OF_RANGE = 5e-3
REL_OF_RANGE_AFTER_START = 1e-3


def disagreements(names, cosim_headers, cosim_rows, value_of):
    """The first sample, per signal, where the other master leaves the bound.

    `cosim_rows` are cosim's rows (time first, from t = 0); `value_of(name, k)` is the
    other master's value of `name` at the time of cosim's row k (k >= 1: neither other
    master has a comparable row at t = 0). Returns one line per offending signal.
    """
    failures = []
    for name in names:
        i = cosim_headers.index(name)
        ours = [r[i] for r in cosim_rows]
        span = max(ours) - min(ours)
        for k in range(1, len(cosim_rows)):
            t = cosim_rows[k][0]
            if IMPACT[0] <= t <= IMPACT[1]:
                continue
            bound = (REL_OF_RANGE if t <= START else REL_OF_RANGE_AFTER_START) * span
            theirs = value_of(name, k)
            if not abs(theirs - ours[k]) <= bound:
                failures.append(f"{name} at t = {t}: other master {theirs}, cosim {ours[k]} "
                                f"(bound {bound:.3g})")
                break
    return failures
