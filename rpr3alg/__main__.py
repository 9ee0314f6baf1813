"""``python -m rpr3alg <stage> ...``: see :mod:`rpr3alg.workflow.cli`.

In a run with the job server (:mod:`rpr3alg.workflow.jobserver`) the command hands the stage to
the server, which runs it in a warm child process; without one it runs the stage itself. This
module imports nothing heavy before it knows which: the hand-over needs only the standard
library."""
import os
import sys


def main(argv: list[str] | None = None) -> int:
    """The command line of :mod:`rpr3alg.workflow.cli`, run here."""
    from .workflow.cli import main as cli_main
    return cli_main(argv)


if __name__ == "__main__":
    from .workflow.jobserver import ENV, forward
    if os.environ.get(ENV):
        status = forward(os.environ[ENV], sys.argv[1:])
        if status is not None:
            sys.exit(status)
    if sys.flags.no_site:
        # the rules run ``python -S -m rpr3alg``: the hand-over above needs no site-packages (20
        # ms of every job's start); the stage does, and site.main() is what -S left out
        import site
        site.main()
    sys.exit(main())
