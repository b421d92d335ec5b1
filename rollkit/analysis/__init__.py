"""Analysis of records: roll-decay analysis (:mod:`~rollkit.analysis.decay`), the diagnosis
loop (:mod:`~rollkit.analysis.diagnose`: what the simulation gets wrong, why, the extension and its gain)
and the paper's measured Table 2 against the hull rungs (:mod:`~rollkit.analysis.table2`)."""
