"""The vehicles frsmc knows, by the core's name (``[vehicle] model`` in scenario files, the
plant's ``type`` in the core's configuration)."""

from __future__ import annotations

from .model import Remus100, VehicleModel
from .nps_auv2 import NpsAuv2

__all__ = ["VEHICLES"]

#: Vehicle classes by the core's name; the first is the default of a scenario file.
VEHICLES: dict[str, type[VehicleModel]] = {cls.name: cls for cls in (Remus100, NpsAuv2)}
