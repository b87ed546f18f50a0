"""``python -m optim`` and the installed ``optim`` command: the command line (see :mod:`optim.cli`)."""

import sys

from optim.blas_threads import limit_for_command_line


def main() -> int:
    """Run the command line; its exit code."""
    limit_for_command_line()  # before numpy is imported (optim.blas_threads says why)
    from optim import cli
    from optim.interrupts import forget_caught_interrupts

    code = cli.main()
    # main() answered every Ctrl-C and SIGTERM with its exit code (130): none may make `python -m` die of SIGINT
    forget_caught_interrupts()
    return code


if __name__ == "__main__":
    sys.exit(main())
