"""Compile the numba kernels into numba's on-disk cache, once.

The pipeline's first job and the test session's start run this, so that later processes load the
compiled code instead of compiling it side by side (``gearstudy warm``; ``python -m gearstudy.warm``).
One default case types every kernel function (numba compiles a function's callees with it). The
compiled builders of a case's tables and the Newton step do not depend on the propagation loop, so
a helper process compiles them on the second core while this one compiles the loop; each loads what
the other has cached by the time it needs it.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import time


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="gearstudy warm", description=__doc__.splitlines()[0])
    ap.add_argument("--no-ramp", action="store_true",
                    help="leave out the torque-ramp driver of the turbulent runs (a study without them)")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    helper = subprocess.Popen([sys.executable, "-c", "from gearstudy.warm import compile_tables; compile_tables()"])
    from .params import GearPair
    from .solver import simulate

    compile_loop()
    res = simulate(GearPair())
    if not args.no_ramp:
        # the torque-ramp driver of the turbulent runs (gearstudy.turbulent; its own compiled functions)
        from . import turbulent

        pair = GearPair()
        turbulent.run(pair, [[pair.T1, pair.T2]] * 2, 1, res.final_state)
    if helper.wait() != 0:
        raise RuntimeError("gearstudy warm: the helper compiling the tables' builders failed (its traceback is above)")
    print(f"numba kernels compiled or loaded in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0


def compile_tables() -> None:
    """The compiled builders of a case's tables (phases, assembly, a system's modal slot), and the
    small compiled pieces of the Newton loop around the propagation loop."""
    import numpy as np

    from . import kernel
    from .params import GearPair

    tab = kernel.build_tables(GearPair(), 32)
    x = np.zeros(tab.nx)
    kernel._code_of(tab.data, x, 0)
    kernel._newton_step(x, x.copy(), np.eye(tab.nx), np.ones(tab.nx), 1.0, 1.0, np.inf, np.empty(tab.nx))


def compile_loop() -> None:
    """The propagation loop, typed on tables with no system built yet (it asks for its first
    system at once: by then the helper may have cached the builders)."""
    import numpy as np

    from . import kernel, model
    from .params import GearPair

    tab = kernel.Tables(GearPair(), 32)
    kernel.propagate(tab, np.zeros(tab.nx), 0, model.all_contact(tab.system), 1)


if __name__ == "__main__":
    sys.exit(main())
