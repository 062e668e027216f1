"""The FMI calls of the master's step loop: their C signatures for ctypes prototypes that take
raw addresses (FMI 2.0 and FMI 3.0), and FMI 3.0's names of the FMI 2.0 functions it renamed."""

from __future__ import annotations

import ctypes

FMI2_LAST_SUCCESSFUL_TIME = 2
#: FMI 3.0's names of the FMI 2.0 functions it renamed (without the prefix); the others keep
#: their name after ``fmi3``.
FMI3_RENAMED = {"GetReal": "GetFloat64", "SetReal": "SetFloat64", "GetFMUstate": "GetFMUState",
                "SetFMUstate": "SetFMUState", "FreeFMUstate": "FreeFMUState",
                "NewDiscreteStates": "UpdateDiscreteStates",
                "GetDerivatives": "GetContinuousStateDerivatives"}

DO_STEP2 = (ctypes.c_int, [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int])
GET_SET_REAL2 = (ctypes.c_int, [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p])
# FMI 3.0: fmi3DoStep's four out-arguments, fmi3Get/SetFloat64's nValues.
DO_STEP3 = (ctypes.c_int, [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_bool]
            + [ctypes.c_void_p] * 4)
GET_SET_FLOAT64 = (ctypes.c_int, [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p,
                                 ctypes.c_size_t])
