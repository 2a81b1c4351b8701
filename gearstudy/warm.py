"""Compile the numba kernels into numba's on-disk cache, once.

The pipeline's first job and the test session's start run this, so that later processes load the
compiled code instead of compiling it side by side (``gearstudy warm``; ``python -m gearstudy.warm``).
One default case types every kernel function (numba compiles a function's callees with it). The work
is shared by two processes on two cores: a helper compiles the propagation loop's helpers
(``kernel.loop_helpers``) and then the tables' builders; this process compiles what it needs to type
the loop (the case arrays, the contact code, the Newton step), waits for the helper's first part,
and compiles the loop, which loads the helpers from the cache.  Each loads what the other has cached
by the time it needs it.
"""
from __future__ import annotations

import argparse
import hashlib
import subprocess
import sys
import time
from importlib import metadata
from pathlib import Path

LOOP_HELPERS_DONE = "loop helpers compiled"
# the modules numba compiles (cache=True: their compiled code is cached beside them)
COMPILED = ("dynamics/kernel.py", "dynamics/lyapunov.py", "gearbox/model.py")


def cache_key(root: Path | None = None) -> str:
    """What numba's on-disk cache of the kernels depends on: the compiled modules' paths and
    sources, and numba's version (a short hex digest).

    The pipeline's warm rule takes it as a parameter, so a change of any of them (a module moved,
    a kernel edited, numba upgraded) reruns the warm job, while the jobs downstream, which take the
    warm job's sentinel as ``ancient()``, are not rerun for it. Reading three files: cheap enough
    for the Snakefile's DAG build.
    """
    root = Path(__file__).resolve().parent if root is None else Path(root)
    digest = hashlib.sha256(metadata.version("numba").encode())
    for name in COMPILED:
        digest.update(name.encode() + b"\0" + (root / name).read_bytes())
    return digest.hexdigest()[:16]


def main(argv=None) -> int:
    """Compile (or load) every numba kernel into numba's on-disk cache (``gearstudy warm``).

    A helper process compiles the loop's helpers and the tables' builders while this one compiles
    the Newton step and the propagation loop, then runs one default case (and, unless
    ``--no-ramp``, the torque-ramp driver of the turbulent runs) so that every kernel is typed.

    Parameters
    ----------
    argv : list of str, optional
        ``["--no-ramp"]`` or ``[]`` (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0; the time taken is printed on stderr.

    Raises
    ------
    RuntimeError
        The helper process failed (its traceback is printed above).
    """
    ap = argparse.ArgumentParser(prog="gearstudy warm", description=__doc__.splitlines()[0])
    ap.add_argument("--no-ramp", action="store_true",
                    help="leave out the torque-ramp driver of the turbulent runs (a study without them)")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    helper = subprocess.Popen([sys.executable, "-c", "from gearstudy.warm import helper; helper()"],
                              stdout=subprocess.PIPE, text=True)
    from gearstudy.dynamics import kernel
    from gearstudy.dynamics.solver import simulate
    from gearstudy.gearbox.params import GearPair

    tab = compile_newton_step()
    ready = helper.stdout.readline().strip() == LOOP_HELPERS_DONE  # else the loop compiles them itself
    compile_loop(tab)
    res = simulate(GearPair())
    if not args.no_ramp:
        # the torque-ramp driver of the turbulent runs (gearstudy.loads.turbulent; its own compiled functions)
        from gearstudy.loads import turbulent

        pair = GearPair()
        turbulent.run(pair, [[pair.T1, pair.T2]] * 2, 1, res.final_state)
    helper.stdout.read()
    if helper.wait() != 0 or not ready:
        raise RuntimeError("gearstudy warm: the helper compiling the loop's helpers and the tables' builders failed "
                           "(its traceback is above)")
    stale = [fn.__name__ for fn, _ in kernel.loop_helpers(tab.data) if fn.stats.cache_misses]
    if stale:
        print(f"gearstudy warm: kernel.loop_helpers has stale signatures for {', '.join(stale)} "
              "(the loop compiled them again)", file=sys.stderr)
    print(f"numba kernels compiled or loaded in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0


def helper() -> None:
    """The helper process: the loop's helpers, a line on stdout, then the tables' builders."""
    from gearstudy.dynamics import kernel
    from gearstudy.gearbox.params import GearPair

    tab = kernel.Tables(GearPair(), default_samples())
    for fn, signature in kernel.loop_helpers(tab.data):
        fn.compile(signature)
    print(LOOP_HELPERS_DONE, flush=True)
    kernel.build_tables(GearPair(), default_samples())  # phases, assembly, a system's modal slot


def default_samples() -> int:
    """Samples per T0 of the default pair at the default options: what its first case uses."""
    from gearstudy.dynamics import kernel
    from gearstudy.dynamics.solver import SolverOptions
    from gearstudy.gearbox.params import GearPair

    return kernel.samples_per_T0_for(GearPair(), SolverOptions.samples_per_period)


def compile_newton_step():
    """Tables with no system built yet, the contact code and the Newton step around the loop."""
    import numpy as np

    from gearstudy.dynamics import kernel
    from gearstudy.dynamics.lyapunov import qr_reorthonormalize
    from gearstudy.gearbox.params import GearPair

    tab = kernel.Tables(GearPair(), default_samples())
    x = np.zeros(tab.nx)
    kernel.region_code(tab.data, x, 0)
    kernel.newton_step(x, x.copy(), np.eye(tab.nx), np.ones(tab.nx), 1.0, 1.0, np.inf, np.empty(tab.nx))
    qr_reorthonormalize(np.eye(tab.nx), np.zeros(tab.nx))  # the loop's QR step (gearstudy.dynamics.lyapunov)
    return tab


def compile_loop(tab) -> None:
    """The propagation loop, typed on tables with no system built yet (it asks for its first
    system at once: by then the helper may have cached the builders)."""
    import numpy as np

    from gearstudy.dynamics import kernel
    from gearstudy.gearbox import model

    kernel.propagate(tab, np.zeros(tab.nx), 0, model.all_contact(tab.system), 1)


if __name__ == "__main__":
    sys.exit(main())
