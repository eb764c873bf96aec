"""Sintered NdFeB grades: guaranteed minimum remanence and intrinsic coercivity, and their temperature dependence.

Each :class:`Grade` holds the **minimum** remanence ``B_r`` [T] and intrinsic coercivity ``H_cj`` [A/m] at 20 C that
vendors guarantee, the reversible temperature coefficients ``alpha_br``, ``beta_hcj`` [1/K] (linear, referred to
20 C, valid over roughly 20-150 C as the datasheets state them), the recoil permeability ``mu_rec`` [-] and, for
information only, the vendors' maximum operating temperature and the length/diameter ratio it is rated at. The
temperature laws are the datasheets' linear definitions

``B_r(T) = B_r(20 C) [1 + alpha_br (T - 20 C)]``,  ``H_cj(T) = H_cj(20 C) [1 + beta_hcj (T - 20 C)]``.

Every value is from at least two vendor datasheets (below); where they disagree the table keeps the conservative
value (the lower ``B_r`` and ``H_cj``, the more negative ``beta_hcj``) and the grade's ``note`` says so. ``H_cj`` in
kOe is converted with 1 kOe = 1000/(4 pi) kA/m = 79.577 kA/m.

Sources (vendor datasheets, cited by key in each grade's ``sources``)
---------------------------------------------------------------------
* ``arnold``: Arnold Magnetic Technologies, "Neodymium Iron Boron Magnet Catalog -- Neodymium-Iron-Boron Magnet
  Grades, Summary Product List & Reference Guide" (www.arnoldmagnetics.com): typical B_r, minimum H_cJ,
  alpha(B_r) = -0.12 %/C, alpha(H_cJ) = -0.750 %/C (N series; -0.618 in another edition), T_w (N52: 60 C).
* ``kj``: K&J Magnetics, "Neodymium Magnet Specifications" (kjmagnetics.com/specs.asp): B_r range and minimum
  H_ci per grade (N52 14.5-14.8 kG, > 11 kOe; SH > 20 kOe except N45SH > 19 kOe; UH > 25 kOe; EH > 30 kOe).
* ``magnetexpert``: Magnet Expert Ltd, "Magnetic properties of neodymium magnets" (www.magnetexpert.com): B_r
  range, minimum H_cj (N52: 1430-1480 mT, 876 kA/m), T_w.
* ``shanghai``: Shanghai Magnet (en.shanghaimagnet.com), "NdFeB Performance Parameter Table": B_r max/min, H_cj min
  (N52: 1.42 T, 955 kA/m), recoil permeability 1.05, alpha_Br -0.12 %/C, alpha_Hcj -0.76 %/C (N series), T_w
  rated at L/D = 0.7.
* ``mainrich``: Mainrich International grade sheets "N38", "N38SH" (www.mainrichinternational.com, values "per
  IEC 60404-5 / GB/T 13560"): alpha_Br -0.12 %/C; beta_HcJ -0.60 %/C (N), -0.50 %/C (SH); T_w 80 / 150 C.
* ``hlmag``: HL Magnet, "NdFeB Dy/Tb diffusion property" (www.hl-magnets.com): UH-class H_cj >= 1990 kA/m, EH-class
  >= 2388 kA/m; alpha_Br -(0.11-0.12) %/C and beta_HcJ -(0.58-0.70) %/C (20-150 C) for normal grades.
* ``albmag``: ALB Magnets, "Specifications of neodymium magnets" (www.albmagnets.com): recoil permeability 1.05.
* ``hyab``: Hyab Magneter, "Neodymium material specification" (adm.hyab.com): T_w by series, N 80 C, SH 150 C,
  UH 180 C, EH 200 C.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from magspring._validate import check_real
from magspring.errors import InputError

__all__ = ["GRADES", "REFERENCE_TEMPERATURE", "SOURCES", "Grade", "get_grade", "temperature_factor"]

REFERENCE_TEMPERATURE: float = 20.0
"""Temperature [C] at which the datasheets give B_r and H_cj (and to which the coefficients refer)."""

_KOE = 1.0e6 / (4.0 * math.pi)  # 1 kOe in A/m (79577.47 A/m)

SOURCES: dict[str, str] = {
    "arnold": "Arnold Magnetic Technologies, Neodymium Iron Boron Magnet Catalog: NdFeB grades summary product list "
              "& reference guide (arnoldmagnetics.com)",
    "kj": "K&J Magnetics, Neodymium Magnet Specifications (kjmagnetics.com/specs.asp)",
    "magnetexpert": "Magnet Expert Ltd, Magnetic properties of neodymium magnets (magnetexpert.com)",
    "shanghai": "Shanghai Magnet, NdFeB performance parameter table (en.shanghaimagnet.com)",
    "mainrich": "Mainrich International, NdFeB grade sheets N38 / N38SH, per IEC 60404-5 / GB/T 13560 "
                "(mainrichinternational.com)",
    "hlmag": "HL Magnet, NdFeB Dy/Tb grain-boundary-diffusion property table (hl-magnets.com)",
    "albmag": "ALB Magnets, Specifications of neodymium magnets (albmagnets.com)",
    "hyab": "Hyab Magneter, Neodymium material specification (adm.hyab.com)",
}
"""Vendor datasheets cited by the grades (key -> citation)."""


@dataclass(frozen=True)
class Grade:
    """A sintered NdFeB grade: datasheet minimum properties at 20 C and their reversible temperature coefficients.

    Parameters
    ----------
    name : str
        Grade name, e.g. ``"N52"`` [-].
    br : float
        Minimum remanence B_r at 20 C [T].
    hcj : float
        Minimum intrinsic coercivity H_cj at 20 C [A/m].
    alpha_br : float
        Reversible temperature coefficient of B_r [1/K] (e.g. -0.0012 for -0.12 %/C).
    beta_hcj : float
        Reversible temperature coefficient of H_cj [1/K] (e.g. -0.0060).
    mu_rec : float
        Recoil (relative) permeability [-].
    max_temperature : float
        Vendors' maximum operating temperature [C]; information only (it depends on the working point, i.e. on
        the shape: see ``rated_ld``). The demagnetisation check (:mod:`magspring.physics.demag`) is the physics.
    rated_ld : float
        Length/diameter ratio of the magnet at which ``max_temperature`` is rated [-].
    sources : tuple of str
        Keys of :data:`SOURCES` the values come from [-].
    note : str
        Where the sources disagree and which value is kept [-].
    """

    name: str
    br: float
    hcj: float
    alpha_br: float
    beta_hcj: float
    mu_rec: float
    max_temperature: float
    rated_ld: float
    sources: tuple[str, ...]
    note: str = ""

    def remanence(self, temperature: float = REFERENCE_TEMPERATURE) -> float:
        """Remanence at ``temperature``: ``B_r(T) = B_r(20 C) [1 + alpha_br (T - 20 C)]`` [T].

        Parameters
        ----------
        temperature : float
            Magnet temperature [C].

        Returns
        -------
        float
            B_r(T) [T] (the grade's minimum).
        """
        return self.br * temperature_factor(self.alpha_br, temperature)

    def coercivity(self, temperature: float = REFERENCE_TEMPERATURE) -> float:
        """Intrinsic coercivity at ``temperature``: ``H_cj(T) = H_cj(20 C) [1 + beta_hcj (T - 20 C)]`` [A/m].

        Parameters
        ----------
        temperature : float
            Magnet temperature [C].

        Returns
        -------
        float
            H_cj(T) [A/m] (the grade's minimum).
        """
        return self.hcj * temperature_factor(self.beta_hcj, temperature)


def temperature_factor(coefficient: float, temperature: float) -> float:
    """Linear reversible factor ``1 + coefficient (T - 20 C)`` [-], refusing temperatures where it is meaningless.

    Parameters
    ----------
    coefficient : float
        Temperature coefficient [1/K].
    temperature : float
        Temperature [C], within -60 ... 250 C (the range NdFeB datasheets cover; the Curie point is ~310 C).

    Returns
    -------
    float
        The factor [-], > 0.
    """
    t = check_real("temperature", temperature, "[C]")
    if not -60.0 <= t <= 250.0:
        raise InputError(
            f"temperature must be within -60 ... 250 [C] (degrees Celsius; the NdFeB datasheets' range), got {t!r}; "
            f"give it in Celsius, e.g. 80 for 80 C"
        )
    f = 1.0 + coefficient * (t - REFERENCE_TEMPERATURE)
    if f <= 0.0:
        raise InputError(f"temperature {t!r} C is beyond where the linear coefficient {coefficient!r} /K holds")
    return f


_N_NOTE = ("alpha_br -0.12 %/C in all sources; beta_hcj -0.60 (mainrich), -0.750 (arnold), -0.76 (shanghai): "
           "-0.76 %/C kept (conservative)")
_HI_NOTE = ("alpha_br -0.12 %/C (mainrich SH, arnold) and -(0.11-0.12) (hlmag): -0.12 kept; beta_hcj -0.50 %/C "
            "(mainrich, SH series) and -(0.58-0.70) (hlmag, all normal grades 20-150 C): -0.60 kept (conservative "
            "against the series value, inside hlmag's range)")
_TW_NOTE = "T_w rated at L/D = 0.7 (shanghai); information only"

GRADES: dict[str, Grade] = {
    g.name: g
    for g in (
        Grade("N35", 1.17, 12.0 * _KOE, -0.0012, -0.0076, 1.05, 80.0, 0.7, ("kj", "magnetexpert", "shanghai", "arnold"),
              "B_r min 1.17 T (magnetexpert, shanghai; kj 11.7 kG); H_cj 12 kOe = 955 kA/m (all). " + _N_NOTE
              + ". " + _TW_NOTE),
        Grade("N42", 1.28, 12.0 * _KOE, -0.0012, -0.0076, 1.05, 80.0, 0.7, ("kj", "magnetexpert", "shanghai", "arnold"),
              "B_r min 1.28 T (magnetexpert, shanghai) kept against 1.30 T (kj 13.0 kG); H_cj 955 kA/m (all). "
              + _N_NOTE + ". " + _TW_NOTE),
        Grade("N52", 1.42, 11.0 * _KOE, -0.0012, -0.0076, 1.05, 60.0, 0.7, ("kj", "magnetexpert", "arnold", "shanghai"),
              "B_r min 1.42 T (shanghai) kept against 1.43 T (magnetexpert) and 1.45 T (kj); H_cj >= 876 kA/m (kj "
              "11 kOe, magnetexpert, arnold) kept against >= 955 kA/m (shanghai). " + _N_NOTE
              + ". T_w 60 C (arnold) kept against 80 C (magnetexpert, shanghai at L/D 0.7); information only"),
        Grade("N42SH", 1.28, 20.0 * _KOE, -0.0012, -0.0060, 1.05, 150.0, 0.7, ("kj", "mainrich", "hlmag", "hyab"),
              "B_r min 1.28 T (GB/T 13560 table as quoted by mainrich) kept against 1.30 T (kj 13.0 kG); H_cj "
              "20 kOe = 1592 kA/m (kj, mainrich SH series). " + _HI_NOTE + ". " + _TW_NOTE),
        Grade("N45SH", 1.32, 19.0 * _KOE, -0.0012, -0.0060, 1.05, 150.0, 0.7, ("kj", "mainrich", "hlmag", "hyab"),
              "B_r min 1.32 T (GB/T 13560) kept against 1.33 T (kj 13.3 kG); H_cj 19 kOe = 1512 kA/m (kj) kept "
              "against the SH-series 1592 kA/m (mainrich). " + _HI_NOTE + ". " + _TW_NOTE),
        Grade("N38UH", 1.22, 25.0 * _KOE, -0.0012, -0.0060, 1.05, 180.0, 0.7, ("kj", "hlmag", "mainrich", "hyab"),
              "B_r min 1.22 T (kj 12.2 kG, GB/T 13560); H_cj 25 kOe = 1989 kA/m (kj), UH class >= 1990 kA/m "
              "(hlmag). " + _HI_NOTE + ". " + _TW_NOTE),
        Grade("N35EH", 1.17, 30.0 * _KOE, -0.0012, -0.0060, 1.05, 200.0, 0.7, ("kj", "hlmag", "mainrich", "hyab"),
              "B_r min 1.17 T (kj 11.7 kG, GB/T 13560); H_cj 30 kOe = 2387 kA/m (kj), EH class >= 2388 kA/m "
              "(hlmag). " + _HI_NOTE + ". " + _TW_NOTE),
    )
}
"""The grade table (name -> :class:`Grade`); recoil permeability 1.05 for all (shanghai, albmag)."""


def get_grade(name: str) -> Grade:
    """The :class:`Grade` called ``name`` (case-insensitive, e.g. ``"n52"``).

    Parameters
    ----------
    name : str
        Grade name [-].

    Returns
    -------
    Grade

    Raises
    ------
    InputError
        For an unknown grade, listing the known ones.
    """
    if isinstance(name, Grade):
        return name
    key = str(name).strip().upper()
    if key not in GRADES:
        raise InputError(
            f"unknown magnet grade {name!r}; known sintered NdFeB grades: {', '.join(GRADES)} "
            f"(add one to magspring.physics.materials.GRADES with its datasheet sources)"
        )
    return GRADES[key]
