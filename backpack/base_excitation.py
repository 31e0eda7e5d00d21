"""The pack on the moving trunk (base excitation), in SI units: the names in one place.

The equation and its solution are where every problem's are: the model in
`backpack.model` (`CubicSuspension` beside `Suspension`), the front door
`backpack.simulate.simulate_base` (its docstring derives
``m z'' + c z' + k z = -m y''(t)``), the result `backpack.results.BaseResponse`
and the frequency response in `backpack.frequency`. This module gathers them
for readers of the walking notebook.
"""
from .frequency import (interface_force_gain, peak_transmissibility_frequency, relative_displacement_gain,
                        transmissibility)
from .model import CubicSuspension, Suspension
from .results import BaseResponse
from .simulate import simulate_base

__all__ = ["BaseResponse", "CubicSuspension", "Suspension", "interface_force_gain",
           "peak_transmissibility_frequency", "relative_displacement_gain", "simulate_base", "transmissibility"]
