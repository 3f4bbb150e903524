"""membrane_sil: shared conventions (quaternions, frames, time, parameters, bags) and the `sil` command.

Nothing here knows the plant or the flight software; both build on it.
"""

__version__ = "0.1.0"
