"""``python -m rpr3alg <stage> ...``: see :mod:`rpr3alg.workflow.cli`.

In a run with the job server (:mod:`rpr3alg.workflow.jobserver`) the command hands the stage to
the server, which runs it in a warm child process; without one it runs the stage itself."""
import os
import sys

if __name__ == "__main__":
    if os.environ.get("RPR3ALG_JOB_SERVER"):
        from .workflow.jobserver import ENV, forward
        status = forward(os.environ[ENV], sys.argv[1:])
        if status is not None:
            sys.exit(status)
    from .workflow.cli import main
    sys.exit(main())
