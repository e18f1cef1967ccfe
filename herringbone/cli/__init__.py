"""Command-line interface: thin wrappers that parse, load, run, save and plot.

Each command lives in its own module, registered on :data:`app` by import.
"""

from __future__ import annotations

import os
import sys

# The matrices here are small (hundreds of DOF): a threaded BLAS costs more than it gains, and
# far more on a loaded machine (a 36-case study: 36 s threaded, 5 s single-threaded). This must
# run before numpy is imported; a user's own setting wins.
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

# Command modules register themselves on `app` when imported.
from herringbone.cli import calibrate as _calibrate  # noqa: F401,E402
from herringbone.cli import campbell as _campbell  # noqa: F401,E402
from herringbone.cli import demo as _demo  # noqa: F401,E402
from herringbone.cli import error_response as _error_response  # noqa: F401,E402
from herringbone.cli import examples as _examples  # noqa: F401,E402
from herringbone.cli import excitation as _excitation  # noqa: F401,E402
from herringbone.cli import load_sharing as _load_sharing  # noqa: F401,E402
from herringbone.cli import modes as _modes  # noqa: F401,E402
from herringbone.cli import ntv as _ntv  # noqa: F401,E402
from herringbone.cli import ntv_branch as _ntv_branch  # noqa: F401,E402
from herringbone.cli import report as _report  # noqa: F401,E402
from herringbone.cli import response as _response  # noqa: F401,E402
from herringbone.cli import ring as _ring  # noqa: F401,E402
from herringbone.cli import sensitivity as _sensitivity  # noqa: F401,E402
from herringbone.cli import sensor as _sensor  # noqa: F401,E402
from herringbone.cli import study as _study  # noqa: F401,E402
from herringbone.cli.app import app  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``herringbone`` command; returns the exit status (2: user error).

    Arrangement notes (``herringbone.errors.ArrangementNote`` warnings) print as one
    ``note: ...`` line each; every user mistake is one ``error: ...`` line, exit 2
    (:mod:`herringbone.cli.boundary`).
    """
    import warnings

    from herringbone.cli.boundary import run
    from herringbone.errors import ArrangementNote

    show = warnings.showwarning

    def note(message, category, *args, **kwargs):
        if issubclass(category, ArrangementNote):
            print(f"note: {message}", file=sys.stderr)
        else:
            show(message, category, *args, **kwargs)

    warnings.showwarning = note
    try:
        return run(app, argv)
    finally:
        warnings.showwarning = show


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
