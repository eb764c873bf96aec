"""Excitation: what drives the suspension from below (signals, road profiles, ISO 8608 roads, the IRI).

One job per module: :mod:`~magspring.excitation.signals` (base-motion signals), :mod:`~magspring.excitation.profile`
(the road profile), :mod:`~magspring.excitation.at_speed` (a road at a speed), :mod:`~magspring.excitation.iso8608`
(ISO 8608 classes, synthesis, estimation), :mod:`~magspring.excitation.features` (roughness features),
:mod:`~magspring.excitation.golden_car` (the IRI of a profile), :mod:`~magspring.excitation.iri_iso8608` (IRI and
ISO 8608 levels, IRI-conditioned profiles); :mod:`~magspring.excitation.roads` and :mod:`~magspring.excitation.iri`
keep the first import paths of their names (the road namespace for users is :mod:`magspring.roads`).
"""
