"""The paper (Jagannathan & Galan, Section IV): :mod:`~gripcore.paper.presets` (its two
cases as configs), :mod:`~gripcore.paper.claims` (its claims as measurements with verdicts)
and :mod:`~gripcore.paper.reproduce` (``gripcore reproduce``: figures and report).

The submodules are imported on use: ``from gripcore.paper import claims``.
"""
