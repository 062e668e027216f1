#!/usr/bin/env python3
"""Writes the hand-made seed inputs of the fuzz corpus (fuzz/seeds/<model>/seed*): each is a
program of reliability::harness (one byte slot, one byte operation, then the arguments). The
seed3-* programs start with FMI3 (0xf3): their operations 34 and up are FMI 3.0 ones (ops3.rs);
the seedme-* programs start with FMI3_ME (0xf5): operations 62 and up are FMI 3.0 Model Exchange
ones (me3.rs)."""
import sys
from pathlib import Path

INST = [0, 0, 171, 1, 0]          # slot 0: instantiate, logger, logging on, valid arguments
INST_QUIET = [0, 0, 169, 1, 0]    # ... logging off
INIT = [0, 29, 0, 0]           # setup (no stop), enter, exit
def steps(n, h=0):             # n steps of STEPS[h], each with a noSetPrior byte
    return [0, 18, n - 1, h] + [0] * n
GET_STATE = [0, 19, 3]
SERIALIZE = [0, 22, 0, 1, 2]
DESER_POOL = [0, 23, 0, 0, 3]
DESER_FIXED = [0, 23, 4, 0, 3, 40, 0, 0, 0, 3, 0, 7, 1, 2]
SET_REAL4 = [0, 8, 4] + [0, 0, 0, 1, 0, 2, 0, 3] + [2, 25, 26, 11] + [1]
REPLAY = [0, 31, 0, 0, 0]
RESET = [0, 7]
TERMINATE = [0, 6]
FREE = [0, 2]
DISCARD_HUGE = [0, 8, 4] + [0, 0, 0, 1, 0, 2, 0, 3] + [15, 15, 15, 15] + [1] + steps(4, 4)

SEEDS = {
    "seed-steps": INST + INIT + steps(32) + TERMINATE + RESET + FREE,
    "seed-states": INST + INIT + steps(4) + GET_STATE + SERIALIZE + DESER_POOL + steps(2)
    + [0, 20, 0] + REPLAY + DESER_FIXED + FREE,
    "seed-values": INST_QUIET + SET_REAL4 + INIT + SET_REAL4 + steps(3) + [0, 10, 4, 0, 0, 0, 5, 0, 9, 6, 1, 1],
    "seed-faults": INST + INIT + DISCARD_HUGE + [0, 16, 8, 0, 0] + RESET + INIT + steps(2),
    "seed-null": [0, 4, 1, 7, 2, 16, 0, 0, 0] + INST + [0, 27, 1, 4, 5, 0, 11] + INIT + [0, 26, 2, 0, 1],
}

FMI3 = [0xF3]
OP3 = 34                            # the first FMI 3.0 operation of an FMI3 program
INST3 = [0, OP3 + 0, 43, 0]         # slot 0: logger, logging on, a name, the right token
INST3_QUIET = [0, OP3 + 0, 41, 0]   # ... logging off
INIT3 = [0, OP3 + 15, 0, 0]         # enter (no stop time), exit
def steps3(n, h=0):                 # n steps of STEPS[h], each with an out-arguments byte
    return [0, OP3 + 14, n - 1, h] + [0] * n
def vrs(*v):                        # an array of these value references (Array::Len(b % 5))
    return [len(v) if len(v) >= 3 else len(v) + 5] + [x for r in v for x in (0, r)]
SET3_U = [0, OP3 + 7] + vrs(0, 1) + [3, 2, 4, 1]          # fmi3SetFloat64(U1, U2 <- 1, -1)
GET3_ALL = [0, OP3 + 9] + vrs(0, 1, 2, 3) + [3, 1]         # fmi3GetFloat64 of four
GET3_WRONG_N = [0, OP3 + 9] + vrs(0, 1) + [0, 1]          # nValues = n + 1: refused
STATE3 = [0, OP3 + 17, 3]
SERIALIZE3 = [0, OP3 + 20, 0, 1, 2]
DESER3_POOL = [0, OP3 + 21, 0, 0, 3]
SET_STATE3 = [0, OP3 + 18, 0]
REPLAY3 = [0, OP3 + 27, 0, 0, 0]
DEPS3 = [0, OP3 + 24, 0, 4, 1, 3, 0]
PARTIALS3 = [0, OP3 + 23] + vrs(4) + vrs(0) + [0, 3, 3, 2, 1]  # d theta1 / d U1 (plant)
INT64 = [0, OP3 + 10, 3] + vrs(200) + [3, 1]
UNDECLARED = [0, OP3 + 11] + vrs(0) + [3, 0]
NOT_OFFERED = [0, OP3 + 26, 1, 0, OP3 + 26, 0]
TERMINATE3 = [0, OP3 + 5]
RESET3 = [0, OP3 + 6]
FREE3 = [0, OP3 + 2]

SEEDS.update({
    "seed3-steps": FMI3 + INST3 + INIT3 + steps3(32) + GET3_ALL + TERMINATE3 + RESET3 + FREE3,
    "seed3-values": FMI3 + INST3_QUIET + SET3_U + INIT3 + SET3_U + steps3(3) + GET3_ALL
    + GET3_WRONG_N + INT64 + UNDECLARED,
    "seed3-states": FMI3 + INST3 + INIT3 + steps3(4) + STATE3 + SERIALIZE3 + DESER3_POOL
    + steps3(2) + SET_STATE3 + REPLAY3 + FREE3,
    "seed3-model": FMI3 + INST3 + DEPS3 + INIT3 + DEPS3 + PARTIALS3 + NOT_OFFERED,
    # Both versions at once: an FMI 2.0 state, serialized, offered to the FMI 3.0 instance.
    "seed3-mixed": FMI3 + INST + INST3 + INIT + INIT3 + steps(2) + GET_STATE + SERIALIZE + DESER3_POOL
    + steps3(2) + FREE + FREE3,
})

FMI3_ME = [0xF5]
OPME = OP3 + 28                     # the first FMI 3.0 Model Exchange operation
NX = 4                              # the plant's continuous states
INST_ME = [0, OPME + 0, 43, 0]      # slot 0: fmi3InstantiateModelExchange, as INST3
def integrate(n, h=0):              # n Euler steps of STEPS[h] (reaching Continuous-Time Mode)
    return [0, OPME + 2, n - 1, h]
def me(which, n=1, null=1, values=(0,) * NX):  # a Model Exchange function (me3.rs, me_call3)
    return [0, OPME + 1, which, n, null] + list(values)
REPLAY_ME = [0, OPME + 3, 7, 0]     # 8 steps, restored, 8 again
EVENT_ITERATION = me(0) + me(1) + me(2)  # fmi3EnterEventMode, UpdateDiscreteStates, EnterCTM

SEEDS.update({
    "seedme-integrate": FMI3_ME + INST_ME + integrate(32) + me(6) + me(7) + me(8)
    + EVENT_ITERATION + integrate(4, 2) + me(0) + me(10) + TERMINATE3 + me(6) + RESET3 + FREE3,
    "seedme-states": FMI3_ME + INST_ME + REPLAY_ME + STATE3 + SERIALIZE3 + DESER3_POOL
    + integrate(4) + SET_STATE3 + REPLAY_ME + FREE3,
    # A wrong state, Co-Simulation beside Model Exchange, a wrong length, NULL, non-finite states.
    "seedme-misuse": FMI3_ME + INST_ME + INIT3 + me(4, values=(25,) + (0,) * (NX - 1)) + RESET3
    + [1, OP3 + 0, 43, 0] + [1, OPME + 1, 5, 1, 1] + [0] * NX + integrate(2)
    + [0, OPME + 1, 5, 0, 3, 1, 0, 0, 0] + RESET3 + integrate(2)
    + [0, OPME + 1, 7, 1, 0, 2] + [0] * NX + RESET3 + integrate(2)
    + me(5, values=(26,) + (0,) * (NX - 1)) + FREE3,
})

out = Path(sys.argv[1])
for name, program in SEEDS.items():
    (out / name).write_bytes(bytes(program))
