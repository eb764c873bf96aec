"""The studies floor: chains the layers over parameter points and returns datasets (no plotting, no report).

The paper's studies (:mod:`magspring.studies.paper`), its Table 3 forensics (:mod:`magspring.studies.forensics`),
the comparison with conventional suspensions (:mod:`magspring.studies.compare`), parameter sweeps and the design
search.
"""
