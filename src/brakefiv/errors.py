"""Named errors of brakefiv.

Every error raised on bad input names the offending file, variable, column or
config key and the problem, so that a user can fix the input without reading code.
"""

from __future__ import annotations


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
