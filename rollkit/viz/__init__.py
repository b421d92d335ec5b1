"""Figures, one function per figure, drawing only: decay (:mod:`~rollkit.viz.decay`), hull
(:mod:`~rollkit.viz.hull`), Ikeda (:mod:`~rollkit.viz.ikeda`), diagnosis (:mod:`~rollkit.viz.diagnose`), Table 2
(:mod:`~rollkit.viz.table2`)."""
