"""
Magnetic against conventional suspensions on one road
=====================================================

:func:`magspring.studies.compare.compare` runs the magnetic quarter car and conventional baselines tuned to the
same static load and natural frequency (linear coil spring, second-order air spring, Duffing spring; same masses,
tyre, coil and end stops) over the *same* road record at the same speed, and prints the physical road bound
beside each. The spring's nonlinearity changes the comfort and the travel a little; it cannot move the harvested
power past the bound.

The same comparison from the command line::

    magspring compare --iso C --length 600m --speed 100km/h --duration 15s
"""

import sys

import matplotlib.pyplot as plt

import magspring as ms
from magspring import roads
from magspring.studies.compare import compare

QUICK = "--full" not in sys.argv[1:]
duration = 15.0 if QUICK else 120.0  # [s]

car = ms.QuarterCar.from_preset("medium-car")
road = roads.iso8608_profile("C", length=100.0 / 3.6 * duration + 50.0, dx=0.05, seed=2)
table = compare(car, road, speed=100.0, unit="km/h", duration=duration)
cols = ["mean_load_power_W", "mean_dissipated_power_W", "road_bound_W", "harvested_share_of_bound", "a_w_m_s2",
        "max_travel_m", "tyre_load_ratio_rms"]
print(table[cols].round(3).to_string())

fig, (ax, ax2) = plt.subplots(1, 2, figsize=(9, 3.4))
table["mean_load_power_W"].plot.bar(ax=ax, color="C0", label="harvested (load)")
ax.axhline(table.attrs["road_bound_W"], color="k", ls="--", label="road bound")
iri_c = roads.iri_from_gd(roads.iso8608_gd0("C"))  # the class's IRI by the library's IRI-Gd relation [m/km]
ax.set(ylabel="mean power [W]", xlabel="", title=f"class C (IRI {iri_c:.1f} m/km), 100 km/h")
ax.legend(fontsize=8)
table["a_w_m_s2"].plot.bar(ax=ax2, color="C2")
ax2.axhline(0.315, color="k", ls=":", label="0.315 m/s^2 (ISO 2631-1 'not uncomfortable')")
ax2.set(ylabel="a_w [m/s^2]", xlabel="", title="ISO 2631-1 weighted RMS body acceleration")
ax2.legend(fontsize=7)
fig.tight_layout()
