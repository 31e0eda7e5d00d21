"""backpack: a backpack on a damped spring, driven by the trunk.

A compendium package for "Analysis of backpack response to trunk motion during
load carriage activity": the model m u'' + c u' + k u = F(t), its forcing, four
solvers and the metrics that judge a design (the paper's system), and the pack
on a moving trunk in SI units with an optional cubic suspension. Both problems
go through one solver contract (`backpack.solvers.problem`); the README's module
map lists which file answers which question.
"""
from .forcing import DEFAULT_HARMONICS, PAPER_FORCE, SquareWave
from .frequency import (interface_force_gain, peak_transmissibility_frequency, relative_displacement_gain,
                        transmissibility)
from .model import CubicSuspension, Suspension
from .results import BaseResponse, Response
from .simulate import simulate, simulate_base, time_grid
from .solvers import METHODS
from .trunk import (HarmonicTrunk, SampledTrunk, read_trunk_csv, step_frequency, walking_speed,
                    write_trunk_csv)
from .units import G, PER_MM, paper_to_si
from .identify import (Identification, IdentificationWarning, identify_frequency, identify_time,
                       pack_acceleration, transfer_function)

__all__ = [
    "BaseResponse", "CubicSuspension", "DEFAULT_HARMONICS", "G", "HarmonicTrunk", "METHODS",
    "PAPER_FORCE", "PER_MM", "Response", "SampledTrunk", "SquareWave", "Suspension",
    "interface_force_gain", "paper_to_si", "peak_transmissibility_frequency", "read_trunk_csv",
    "relative_displacement_gain", "simulate", "simulate_base", "step_frequency", "time_grid",
    "transmissibility", "walking_speed", "write_trunk_csv",
]

# the measured trunk: accelerometer reader, walking bouts, the GaitPy demo recording
from .accelerometer import (BoutParameters, TrunkFilter, WalkingBout, detect_bouts, estimate_step_frequency,
                            read_accelerometer_csv)
from .datasets import gaitpy_demo_path, walking_bouts

__all__ += ["BoutParameters", "TrunkFilter", "WalkingBout", "detect_bouts", "estimate_step_frequency",
            "gaitpy_demo_path", "read_accelerometer_csv", "walking_bouts"]
__all__ += ["Identification", "IdentificationWarning", "identify_frequency", "identify_time",
            "pack_acceleration", "transfer_function"]
