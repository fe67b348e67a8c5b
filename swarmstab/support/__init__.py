"""Application support: atomic output sets, progress bars, the text of the CLI and the one family
of input validators.

Nothing here computes a number of the analysis. Every layer may use it (the scenario checks
its fields with :mod:`~swarmstab.support.checks`; validation, the report and the CLI write with
:mod:`~swarmstab.support.outputs` and show :mod:`~swarmstab.support.progress`); it imports no
layer but :mod:`swarmstab.derivations.errors`.
"""
