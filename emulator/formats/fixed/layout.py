"""The fixed unit's prepared table: its columns and the two codes a statement can be.

Per operation ``k`` (row ``k``), per real slot ``s`` (row ``s``), the ROM sine table
(row ``i``), the table's parameters (row 0); then the native statement's parameters
(:data:`.native.PARAMS`) and the cost row (exact: :mod:`.costs`; native:
:mod:`.native_costs`).  The unit (:mod:`.unit`) fills it; the kernels and the
round-off model (:mod:`.roundoff`) read it.
"""
from . import costs, native, native_costs

__all__ = ["CODES", "EXACT", "NATIVE", "COLUMNS", "NOT_CONST", "NP", "COST", "N_COLS",
           "OPC", "FA", "FB", "FO", "FC", "WO", "RND", "OVF", "SLOT_F", "SINE", "P_INDEX",
           "P_QUARTER", "P_TF", "MODE", "SLOT_W", "SLOT_RND", "SLOT_OVF", "WA", "WB", "WC",
           "SAT", "CA", "CB"]

#: The two codes a fixed-point statement can be (the unit's ``code``).
CODES = ("native", "exact")
EXACT, NATIVE = 0, 1

COLUMNS = ("op", "fa", "fb", "fo", "fc", "wo", "rnd", "ovf", "slot_frac", "sine", "index_bits",
           "quarter", "table_frac", "mode", "slot_words", "slot_rnd", "slot_ovf", "wa", "wb",
           "wc", "sat", "ca", "cb")
(OPC, FA, FB, FO, FC, WO, RND, OVF, SLOT_F, SINE, P_INDEX, P_QUARTER, P_TF, MODE, SLOT_W,
 SLOT_RND, SLOT_OVF, WA, WB, WC, SAT, CA, CB) = range(len(COLUMNS))
NOT_CONST = -(1 << 62)       # CA/CB of an operand that is not a constant
NP = len(COLUMNS)
COST = NP + native.N_PARAMS
N_COLS = COST + max(costs.N_WHEN, native_costs.ROW)
