"""The CLI's error boundary: every user mistake becomes one line on stderr and exit status 2.

typer has shipped with click as a dependency (typer < 0.20) and with its own vendored copy
(``typer._click``, later versions); the usage errors of both are recognised by their class
names, so the boundary holds under every version pyproject.toml allows.
"""

from __future__ import annotations

import sys

#: click usage errors, by class name (click and typer's vendored copy alike).
USAGE_ERRORS = {
    "UsageError", "BadParameter", "MissingParameter", "NoSuchOption", "BadOptionUsage",
    "BadArgumentUsage", "FileError", "ClickException",
}


#: exit status of an interrupted run (128 + SIGINT)
INTERRUPTED = 130


def _is_click(exc: BaseException, names: set[str]) -> bool:
    return any(
        cls.__name__ in names and cls.__module__.split(".")[0] in ("click", "typer")
        for cls in type(exc).__mro__
    )


def one_line(text: str) -> str:
    """``text`` on one line (click messages can span several)."""
    return " ".join(str(text).split())


def run(app, argv: list[str] | None) -> int:
    """Run the typer ``app`` on ``argv``; returns the exit status.

    0 success; 2 a user mistake (bad flag, bad config, unwritable output), printed as
    ``error: FIELD: PROBLEM``; 130 interrupted. Anything else is a bug and keeps its
    traceback.
    """
    from herringbone.errors import HerringboneError

    try:
        code = app(args=argv, standalone_mode=False)
    except HerringboneError as exc:
        print(f"error: {one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return INTERRUPTED
    except SystemExit as exc:  # --help, study's interrupted exit
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    except BrokenPipeError:  # `herringbone ... | head`
        return 0
    except Exception as exc:
        if type(exc).__name__ == "NoArgsIsHelpError":  # `herringbone` alone: help shown
            exc.show()
            return 2
        if _is_click(exc, USAGE_ERRORS):
            message = exc.format_message() if hasattr(exc, "format_message") else str(exc)
            print(f"error: {one_line(message)} (see --help)", file=sys.stderr)
            return 2
        if _is_click(exc, {"Abort"}):
            print("aborted", file=sys.stderr)
            return 1
        raise
    if code == INTERRUPTED:  # typer turns KeyboardInterrupt into a returned Exit(130)
        print("interrupted", file=sys.stderr)
    return code if isinstance(code, int) else 0
