"""Metrics of a simulated record: ride comfort after ISO 2631-1, and the physical bounds on the harvestable power.

One job per module: :mod:`~magspring.metrics.weighting` (the ISO 2631-1 frequency weightings, in both domains),
:mod:`~magspring.metrics.exposure` (weighted RMS, MTVV, VDV, crest factor, comfort bands),
:mod:`~magspring.metrics.comfort` (the summary of one record, and every comfort name under one path) and
:mod:`~magspring.metrics.bound` (the road and power bounds).
"""
