"""
The road bound: what any suspension can harvest on a road
=========================================================

A quarter car on an ISO 8608 road with waviness w = 2 dissipates on average ``P = pi^2 k_t Gd(n0) n0^2 V``
(Zuo & Zhang 2013, in the ISO 8608 one-sided convention; :func:`magspring.metrics.bound.road_bound`), whatever its
spring, damper and masses: the road does that much work on the tyre and no more. Harvested power is a part of
it. For a 200 kN/m tyre on a class C road (Gd(n0) = 256e-6 m^3, an IRI of about 8.7 m/km by
:func:`magspring.roads.iri_from_gd`) at 100 km/h that is about 140 W, against the 83.64 kW of the paper's Table 3.
The paper's own road (mean IRI 2.79 m/km) allows about 23 W at 100 km/h (:doc:`../physics/bounds`).

The ``medium-car`` preset (:class:`magspring.QuarterCar`: the paper's magnets, a 40 kg wheel, a coil with
2 ohm + 2 ohm) rides the same road at several speeds in one batch (:func:`magspring.solve.batch.run_batch`).
Its total dissipation follows the bound; its load harvests about 43 % of it.
"""

import sys

import matplotlib.pyplot as plt
import numpy as np

import magspring as ms
from magspring import roads
from magspring.metrics.bound import road_bound
from magspring.solve.batch import run_batch

QUICK = "--full" not in sys.argv[1:]
speeds_kmh = np.array([30.0, 60.0, 100.0, 130.0]) if QUICK else np.arange(20.0, 131.0, 10.0)
duration = 12.0 if QUICK else 120.0  # [s] per speed

car = ms.QuarterCar.from_preset("medium-car")
profile = roads.iso8608_profile("C", length=float(speeds_kmh.max() / 3.6 * (duration + 1.0) + 50.0), dx=0.05, seed=1)
gd0 = roads.iso8608_gd0("C")
points = [(car, profile.at_speed(v, unit="km/h", duration=duration + 1.0)) for v in speeds_kmh]
results = run_batch(points, duration, settle=2.0)

bound = np.array([road_bound(gd0=gd0, speed=v / 3.6, tyre_stiffness=car.tyre_stiffness) for v in speeds_kmh])
dissipated = np.array([r.summary["mean_dissipated_power_W"] for r in results])
load = np.array([r.summary["mean_load_power_W"] for r in results])

fig, ax = plt.subplots(figsize=(7, 3.8))
ax.plot(speeds_kmh, bound, "k-", label="road bound pi^2 k_t Gd(n0) n0^2 V")
ax.plot(speeds_kmh, dissipated, "o", label="simulated total dissipation")
ax.plot(speeds_kmh, load, "s", label="simulated load (harvested) power")
ax.set(xlabel="speed [km/h]", ylabel="mean power [W]",
       title=f"medium-car on ISO 8608 class C (IRI {roads.iri_from_gd(gd0):.1f} m/km), 200 kN/m tyre")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
fig.tight_layout()

# %%
for v, b, d, ld in zip(speeds_kmh, bound, dissipated, load, strict=True):
    print(f"{v:5.0f} km/h: bound {b:6.1f} W, dissipated {d:6.1f} W, harvested {ld:5.1f} W ({ld / b:.0%} of the bound)")
print("the paper's Table 3 at 100 km/h: 83640 W")
