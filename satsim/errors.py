"""Exceptions that carry a user-facing message and a process exit code."""


class SatsimError(Exception):
    """Base class: ``str(err)`` is the message shown to the user."""

    exit_code = 1


class ScenarioError(SatsimError):
    """The scenario (YAML or ``--set`` overrides) is invalid; nothing has been written."""

    exit_code = 2

    def __init__(self, problems: list[str] | str):
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        super().__init__("\n".join(self.problems))


class SimulationDiverged(SatsimError):
    """A time-domain simulation produced non-finite or exploding values."""

    exit_code = 3


class DataFileError(SatsimError):
    """A data file given on the command line (a run folder, a measured FRF) cannot be read or
    matched; nothing has been written."""

    exit_code = 2


class OutputError(SatsimError):
    """A result cannot be written faithfully in the requested file format."""

    exit_code = 1


class Terminated(SystemExit):
    """SIGTERM arrived (``satsim.outputs.run_folder`` raises it so cleanup runs, as Ctrl-C's
    KeyboardInterrupt does); a SystemExit, so ``except Exception`` blocks let it pass."""

    def __init__(self, signum: int):
        self.signum = signum
        super().__init__(128 + signum)


class NumericalFailure(SatsimError):
    """A numerical library failed on the model (a factorisation, an eigen solve, non-finite
    numbers): one line naming the stage, what failed and, where the scenario shows one, the
    likely cause (``hint``, set by the command that knows the scenario); nothing written."""

    exit_code = 3

    def __init__(self, stage: str, what: str, hint: str | None = None):
        self.stage, self.what, self.hint = stage, what, hint
        super().__init__(stage)

    def __str__(self) -> str:
        cause = f"; likely cause: {self.hint}" if self.hint else ""
        return f"{self.stage} failed: {self.what}{cause}"
