#!/usr/bin/env python3
"""Writes the hand-made seed inputs of the fuzz corpus (fuzz/corpus/<model>/seed-*): each is a
program of reliability::harness (one byte slot, one byte operation, then the arguments)."""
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

out = Path(sys.argv[1])
for name, program in SEEDS.items():
    (out / name).write_bytes(bytes(program))
