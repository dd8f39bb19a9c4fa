"""The optional dependencies (the package's extras), imported when a function needs them, with
a message that names the extra to install instead of a bare ``ModuleNotFoundError``."""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["require"]

#: Module -> the extra of ``pyproject.toml`` that installs it.
_EXTRAS = {"control": "control", "pandas": "pandas", "matplotlib": "plot"}


def require(module: str, what: str) -> Any:
    """Import ``module`` or say which extra installs it.

    Parameters
    ----------
    module : str
        ``"control"``, ``"pandas"`` or ``"matplotlib"``.
    what : str
        The function that needs it, for the message (``"SimulationResult.to_pandas()"``).

    Returns
    -------
    module
        The imported module.

    Raises
    ------
    ModuleNotFoundError
        ``module`` is not installed; the message names the extra, e.g.
        ``pip install 'frsmc[pandas]'``.
    """
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name != module:  # the module is there but one of its own imports failed
            raise
        extra = _EXTRAS.get(module, module)
        raise ModuleNotFoundError(
            f"{what} needs {module}, which is not installed: pip install 'frsmc[{extra}]' "
            f"(or pip install {module})",
            name=module,
        ) from None
