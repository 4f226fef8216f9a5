"""CasADi, imported when it is first used rather than when a kinematics module is.

A process whose kinematic models all come from the disk cache (`kinematics.model_cache`: a
cold `mmpr-plan` after the first) evaluates them with numpy and the compiled kernels and
never needs CasADi, whose import costs about 25 ms. The modules of this package that build
or read CasADi Functions refer to it as ``ca``, this module's `casadi`: a stand-in that
imports the real module at the first use of one of its attributes, then holds its
attributes as its own (later lookups are plain attribute reads). ``'casadi' in sys.modules``
then says whether it was needed.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["casadi"]


class _Deferred:
    """A module imported at the first use of one of its attributes."""

    def __init__(self, name: str):
        self.__dict__["_deferred_name"] = name

    def __getattr__(self, attr: str) -> Any:  # only for attributes not copied yet
        module = importlib.import_module(self.__dict__["_deferred_name"])
        self.__dict__.update(vars(module))
        return getattr(module, attr)

    def __repr__(self) -> str:
        return f"<deferred module {self.__dict__['_deferred_name']!r}>"


casadi: Any = _Deferred("casadi")
"""CasADi (`import casadi`), imported at its first use."""
