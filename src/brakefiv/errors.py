"""Named errors of brakefiv.

Every error raised on bad input names the offending file, variable, column or
config key and the problem, so that a user can fix the input without reading code.
"""

from __future__ import annotations

__all__ = [
    "BrakefivError",
    "RigFormatError",
    "CampaignError",
    "ConfigError",
    "InputDataError",
    "ImplausibleDataError",
    "ImplausibleCampaignError",
    "OutputError",
    "OutputWriteError",
]


class BrakefivError(Exception):
    """Base class of all brakefiv errors."""


class RigFormatError(BrakefivError):
    """A rig file violates the ``brakefiv-rig/1`` data format.

    The message always starts with the file path.
    """

    def __init__(self, path: object, problem: str) -> None:
        self.path = str(path)
        self.problem = problem
        super().__init__(f"{self.path}: {problem}")


class CampaignError(BrakefivError):
    """A campaign is inconsistent (e.g. runs disagree in ``friction_radius``, no runs)."""


class ConfigError(BrakefivError):
    """A configuration value is invalid beyond what the JSON schema can express."""


class InputDataError(BrakefivError):
    """Tabular input (e.g. a CSV given to ``python -m brakefiv identify``) is invalid.

    The message names the column or row and the problem.
    """


class ImplausibleDataError(RigFormatError):
    """A rig file passes the format but its content cannot be physically right.

    Raised by the plausibility checks of :mod:`brakefiv.preprocess.plausibility` (catalogue
    in ``docs/rig-data-format.md``). ``check`` is the catalogue code (e.g.
    ``"speed_units"``); the message starts with the file path and names the check, the
    variable or attribute, the expected value and the value found.
    """

    def __init__(self, path: object, check: str, problem: str) -> None:
        self.check = check
        super().__init__(path, f"implausible [{check}]: {problem}")


class ImplausibleCampaignError(CampaignError):
    """Runs of a campaign are each plausible but cannot all be right together (e.g. two
    files with the same content, torque signs that disagree). ``check`` is the catalogue
    code of :mod:`brakefiv.preprocess.plausibility`."""

    def __init__(self, check: str, problem: str) -> None:
        self.check = check
        super().__init__(f"implausible [{check}]: {problem}")


class OutputError(BrakefivError):
    """An output cannot be written (an unwritable path, a failed figure); names the option or file."""


class OutputWriteError(BrakefivError):
    """An output could not be written for a reason outside the data: a full file system, a
    disk quota, the process's file-size limit (``ulimit -f``). The message names the file,
    the limit and the value found."""
