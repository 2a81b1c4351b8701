"""Planetary stages (torsional model, Lin & Parker 1999; Kahraman 1994) as ordinary meshes of a train.

A stage has a sun, a ring, a carrier and N identical planets.  Sun, ring and carrier are bodies of
the train (declared under ``bodies``) or ``ground``; the planets are bodies created by the stage
(``<stage>.p1`` …, polar inertia I_p, no shafts), and their mass m_p rides on the carrier at the pin
radius r_c: N·m_p·r_c² joins the carrier's inertia.  Each planet has a sun–planet and a ring–planet
mesh (``<stage>.sun-p1``, ``<stage>.ring-p1`` …): 2N ordinary meshes of the train, each with its own
backlash, contact states and classification.

Signs of the deflections (the derivation, once)
-----------------------------------------------
All angles of a stage (θ_s, θ_r, θ_c and the planets' θ_p) are absolute rotations about the nominal
motion, positive in one common sense (the stage's θ direction; a torque on any of them is + in it).
In the frame of the carrier the pins are fixed, the sun turns by θ_s − θ_c, the ring by θ_r − θ_c
and planet p by θ_p − θ_c about its pin.  There each mesh is a pair with fixed centres:

* sun–planet, an external pair: rolling without deflection turns the two in opposite senses,
  rb_s(θ_s − θ_c) = −rb_p(θ_p − θ_c); the deflection along the line of action is

      δ_sp = rb_s(θ_s − θ_c) + rb_p(θ_p − θ_c) = rb_s θ_s + rb_p θ_p − (rb_s + rb_p) θ_c;

* ring–planet, an internal pair: rolling turns both in the same sense,
  rb_r(θ_r − θ_c) = rb_p(θ_p − θ_c); the deflection is

      δ_rp = rb_r(θ_r − θ_c) − rb_p(θ_p − θ_c) = rb_r θ_r − rb_p θ_p − (rb_r − rb_p) θ_c.

The carrier enters with the pin radius projected on the line of action, r_c cos α = rb_s + rb_p on
the sun side and rb_r − rb_p on the ring side (equal when the stage closes; the base radii are used
so that a rigid rotation of the whole stage deflects no mesh exactly).  In Lin & Parker's
u = r·θ coordinates these are δ_sp = u_s + u_p − u_c cos α and δ_rp = u_r − u_p − u_c cos α.
The orientation is chosen so that both meshes of a planet are on their drive flank (δ > b) when
a positive torque on the sun drives the stage: the planet's equilibrium rb_p F_sp − rb_p F_rp = 0
gives F_rp = F_sp, and the carrier then carries −(rb_s + rb_r)/rb_s times the sun torque (the
ratio 1 + z_r/z_s with the ring fixed).  A sun–planet mesh is written driver = sun, driven =
planet; a ring–planet mesh driver = ring, driven = planet (``internal``).

Kinematics: nominal speeds obey Willis' equation z_s (n_s − n_c) + z_r (n_r − n_c) = 0, a planet
turns at n_p = n_c − (n_s − n_c) z_s/z_p; the mesh frequency is relative to the carrier,
f = |n_s − n_c| z_s/60 (= |n_r − n_c| z_r/60).

Mesh phasing (Parker & Lin 2004)
--------------------------------
Planet positions ψ_i are measured from planet 1 in the sense in which the sun turns relative to the
carrier.  A sun tooth that meshes at planet 1 at t = 0 reaches planet i after ψ_i/(Ω_s − Ω_c), and
the teeth follow one mesh period apart, so the sun–planet mesh of planet i lags planet 1's by
γ_si = frac(z_s ψ_i/2π) mesh periods; the ring turns the other way relative to the carrier, so
γ_ri = frac(−z_r ψ_i/2π).  With equally spaced planets and the assembly condition
(z_s + z_r)/N integer, γ_ri = γ_si.  The ring–planet mesh of a planet lags its sun–planet mesh by
γ_rs: the sun-side and ring-side pitch points are half a planet turn (z_p/2 pitches) apart and the
two meshes act on opposite flanks of a planet tooth (half a pitch further for standard teeth with
zero backlash), so γ_rs = frac((z_p + 1)/2): 0 for an odd, 1/2 for an even planet tooth number
(pitch-point passage as the reference of both meshes).  A lag γ enters the transmission error as
e(t) = e_m + e_r sin(ω t + φ − 2πγ), and its harmonic n (``te_harmonics``) as e_n sin(n ω t + φ_n − 2πnγ):
the same delay γ/f in time.
"""
from __future__ import annotations

import dataclasses
import math
from fractions import Fraction

from gearstudy.core.checks import as_number, check_number
from gearstudy.core.errors import InputError
from gearstudy.gearbox.train import (
    BLANK_SPEC,
    GROUND,
    MESH_SPEC,
    Body,
    Mesh,
    apply_geometry,
    blank_from_mapping,
    block_as_dict,
    geometry_as_dict,
    km_harmonics_as_list,
    parse_geometry,
    parse_km_harmonics,
    parse_te_harmonics,
    te_harmonics_as_list,
)

PRESSURE_ANGLE_DEG = 20.0
# rb/z of sun, ring and planet, and the pin radius against (rb_s + rb_p)/cos α, may differ by this
GEOMETRY_RTOL = 0.02
# a profile-shifted stage: the pin radius at most this far (relative) above the smaller zero-backlash
# working centre distance of its two meshes
CLOSURE_RTOL = 1e-3
STAGE_KEYS = ("name", "sun", "ring", "carrier", "planets", "meshes", "pressure_angle_deg", "sun_sense", "set")
MEMBER_KEYS = {"sun": ("body", "z", "rb"), "ring": ("body", "z", "rb"), "carrier": ("body", "r")}
PLANET_KEYS = ("n", "z", "rb", "inertia", "mass", "blank", "angles_deg")
LAW_KEYS = ("km", "cm", "backlash_m", "em", "er", "phi", "km_var", "contact_ratio")
LAW_FILE_KEYS = LAW_KEYS + ("te_harmonics", "km_harmonics", "geometry")
LAW_DEFAULTS = {"phi": 0.0, "km_var": 0.0, "contact_ratio": 1.6}


@dataclasses.dataclass(frozen=True)
class MeshLaw:
    """The mesh law shared by a stage's sun–planet (or ring–planet) meshes.

    Each planet's mesh takes it with its own phase lag (:meth:`PlanetaryStage.meshes`). Ranges as the
    train's mesh keys (``gearstudy.gearbox.train.MESH_SPEC``), checked by :func:`stage_from_mapping`.

    Attributes
    ----------
    km : float
        Mean mesh stiffness (N/m).
    cm : float
        Mesh damping (N·s/m).
    backlash_m : float
        Backlash b, half-width of the dead zone (m).
    em, er : float
        Mean transmission error and its amplitude (m).
    phi : float
        Transmission-error phase of planet 1's meshes (rad).
    km_var : float
        Rectangular stiffness wave, peak-to-peak over k_m.
    contact_ratio : float
        ε of the stiffness wave.
    te_harmonics : tuple
        (order, amplitude_m, phase_rad) of planet 1's meshes (gearstudy.gearbox.train.Mesh).
    km_harmonics : tuple
        The smooth stiffness wave (order, amplitude, phase_rad); each planet's lags by its km_lag.
    geometry : tuple
        The law's geometry block (gearstudy.gearbox.train.parse_geometry), () without one.
    derived : tuple
        The law's keys the block fixed (km, contact_ratio); not compared.
    """
    km: float
    cm: float
    backlash_m: float
    em: float
    er: float
    phi: float = 0.0
    km_var: float = 0.0
    contact_ratio: float = 1.6
    te_harmonics: tuple = ()   # (order, amplitude_m, phase_rad) of planet 1's meshes (gearstudy.gearbox.train.Mesh)
    km_harmonics: tuple = ()   # the smooth stiffness wave (order, amplitude, phase_rad); each planet's lags by its km_lag
    geometry: tuple = ()   # the law's geometry block (gearstudy.gearbox.train.parse_geometry), () without one
    derived: tuple = dataclasses.field(default=(), compare=False)  # the law's keys it fixed (km, contact_ratio)

    @property
    def module_m(self) -> float:
        """The module of the law's geometry block (m), NaN without one."""
        return dict(self.geometry)["module_mm"] * 1e-3 if self.geometry else math.nan


@dataclasses.dataclass(frozen=True)
class PlanetaryStage:
    """One planetary stage (see the module docstring); values checked by :func:`stage_from_mapping`.

    A sun, a ring, a carrier and N identical planets: sun, ring and carrier are bodies of the train
    (or ground), the planets bodies the stage creates (``<stage>.p1`` …), each with a sun–planet and a
    ring–planet mesh (``<stage>.sun-p1``, ``<stage>.ring-p1`` …), ordinary meshes of the train.

    Attributes
    ----------
    name : str
        The stage's name, the prefix of its planets and meshes.
    sun, ring, carrier : str
        Bodies of the train, or ``GROUND`` (at most one of them).
    z_sun, z_ring, z_planet : int
        Teeth; z_ring = z_sun + 2 z_planet for standard gears, else the working centre distances close.
    rb_sun, rb_ring, rb_planet : float
        Base radii (m).
    r_carrier : float
        Pin radius r_c (m): (rb_sun + rb_planet)/cos α, or with geometry blocks the working centre
        distance of both meshes.
    n_planets : int
        N.
    planet_inertia : float
        I_p (kg·m²), about the planet's own axis.
    planet_mass : float
        m_p (kg); N·m_p·r_c² joins the carrier's inertia.
    sun_law, ring_law : MeshLaw
        The law of the sun–planet and of the ring–planet meshes.
    angles_deg : tuple of float
        Planet positions (deg); () = equally spaced.
    pressure_angle_deg : float
        α (deg), for the pin radius.
    ring_sun_lag : float or None
        γ_rs of a stage whose geometry blocks give profile shifts (:func:`ring_sun_lag`); None: the
        standard-gear value frac((z_p + 1)/2).
    sun_sense : int
        1 when the sun turns relative to the carrier in the stage's θ sense, −1 against it (only the
        phasing of profile-shifted planets depends on it).
    planet_blank : tuple
        The planets' ``blank`` block (gearstudy.gearbox.train.BLANK_SPEC) their inertia and mass came
        from; () when typed.

    References
    ----------
    Lin, J. and Parker, R. G. (1999). Analytical characterization of the unique properties of planetary
    gear free vibration. J. Vib. Acoust. 121(3), 316–321 (the purely rotational model).

    Kahraman, A. (1994). Natural modes of planetary gear trains. J. Sound Vib. 173(1), 125–130.

    Parker, R. G. and Lin, J. (2004). Mesh phasing relationships in planetary and epicyclic gears.
    J. Mech. Des. 126(2), 365–370 (the mesh phasing).
    """
    name: str
    sun: str               # body or GROUND
    ring: str
    carrier: str
    z_sun: int
    z_ring: int
    z_planet: int
    rb_sun: float          # base radii (m)
    rb_ring: float
    rb_planet: float
    r_carrier: float       # pin radius (m)
    n_planets: int
    planet_inertia: float  # kg·m², about the planet's own axis
    planet_mass: float     # kg
    sun_law: MeshLaw
    ring_law: MeshLaw
    angles_deg: tuple[float, ...] = ()   # () = equally spaced
    pressure_angle_deg: float = PRESSURE_ANGLE_DEG
    ring_sun_lag: float | None = None    # γ_rs of profile-shifted planets (from the geometry); None: standard
    planet_blank: tuple = ()             # the planets' blank block their inertia and mass came from
    sun_sense: int = 1                   # the sun turns relative to the carrier with (1) or against (−1) θ

    # ---- names

    @property
    def members(self) -> tuple[str, str, str]:
        """(sun, ring, carrier): body names or GROUND."""
        return self.sun, self.ring, self.carrier

    @property
    def planet_names(self) -> tuple[str, ...]:
        """The planets' body names, ``<stage>.p1`` … ``<stage>.pN``."""
        return tuple(f"{self.name}.p{i + 1}" for i in range(self.n_planets))

    @property
    def mesh_names(self) -> tuple[str, ...]:
        """The stage's mesh names: the N sun–planet meshes (``<stage>.sun-p1`` …), then the N ring–planet meshes."""
        return tuple(f"{self.name}.{side}-p{i + 1}" for side in ("sun", "ring") for i in range(self.n_planets))

    @property
    def carrier_inertia_added(self) -> float:
        """N·m_p·r_c²: the planets' mass on the carrier (kg·m²)."""
        return self.n_planets * self.planet_mass * self.r_carrier ** 2

    # ---- phasing

    @property
    def equally_spaced(self) -> bool:
        """No ``angles_deg``: the planets are 360°/N apart."""
        return not self.angles_deg

    def planet_angles_deg(self) -> tuple[float, ...]:
        """ψ_i from planet 1 (deg), in the sense in which the sun turns relative to the carrier.

        Returns
        -------
        tuple of float
            360 i/N for equal spacing, else the given angles less planet 1's.
        """
        if self.equally_spaced:
            return tuple(360.0 * i / self.n_planets for i in range(self.n_planets))
        return tuple(a - self.angles_deg[0] for a in self.angles_deg)

    def _turns(self, i: int):
        """ψ_i/2π: exact for equal spacing."""
        if self.equally_spaced:
            return Fraction(i, self.n_planets)
        return self.planet_angles_deg()[i] / 360.0

    @staticmethod
    def _frac(x) -> float:
        f = x - math.floor(x)
        if isinstance(f, float) and min(f, 1.0 - f) < 1e-9:
            return 0.0
        return float(f)

    @property
    def ring_sun_phase(self) -> float:
        """γ_rs: lag of a planet's ring–planet mesh behind its sun–planet mesh (periods)."""
        if self.ring_sun_lag is not None:
            return self.ring_sun_lag
        return self._frac(Fraction(self.z_planet + 1, 2))

    def sun_phase(self, i: int) -> float:
        """γ_si = frac(z_s ψ_i/2π), planet i counted from 0.

        Parameters
        ----------
        i : int
            The planet's index (0: planet 1).

        Returns
        -------
        float
            The sun–planet mesh's lag behind planet 1's, in mesh periods, in [0, 1).
        """
        return self._frac(self.z_sun * self._turns(i))

    def ring_phase(self, i: int) -> float:
        """γ_ri = frac(−z_r ψ_i/2π).

        Parameters
        ----------
        i : int
            The planet's index (0: planet 1).

        Returns
        -------
        float
            The ring–planet mesh's lag behind planet 1's ring–planet mesh, in mesh periods, in [0, 1).
        """
        return self._frac(-self.z_ring * self._turns(i))

    @property
    def phasing(self) -> list[dict]:
        """One row per planet: its angle, the sun–planet lag γ_si, the ring–planet lag γ_ri behind
        planet 1's ring mesh, γ_rs and the ring–planet mesh's lag behind planet 1's sun mesh
        (all in mesh periods, in [0, 1))."""
        rows = []
        for i, (planet, angle) in enumerate(zip(self.planet_names, self.planet_angles_deg())):
            gs, gr = self.sun_phase(i), self.ring_phase(i)
            rows.append({"stage": self.name, "planet": planet, "angle_deg": angle,
                         "sun_mesh": f"{self.name}.sun-p{i + 1}", "ring_mesh": f"{self.name}.ring-p{i + 1}",
                         "sun_phase": gs, "ring_phase": gr, "ring_sun_phase": self.ring_sun_phase,
                         "ring_phase_total": self._frac(gr + self.ring_sun_phase)})
        return rows

    # ---- the stage as bodies and meshes

    def planets(self) -> tuple[Body, ...]:
        """The planets as bodies of the train: polar inertia I_p, no shafts."""
        return tuple(Body(name, self.planet_inertia) for name in self.planet_names)

    def lines(self, planet: str) -> tuple[tuple, tuple]:
        """(sun–planet, ring–planet) direction vectors as (body, coefficient) pairs.

        δ_sp = rb_s θ_s + rb_p θ_p − (rb_s + rb_p) θ_c and δ_rp = rb_r θ_r − rb_p θ_p − (rb_r − rb_p) θ_c
        (the module docstring derives them); a grounded member has no term.

        Parameters
        ----------
        planet : str
            The planet's body name.

        Returns
        -------
        tuple of two tuples of (str, float)
        """
        s, r, c = self.sun, self.ring, self.carrier
        rs, rr, rp = self.rb_sun, self.rb_ring, self.rb_planet
        sun = ((s, rs), (planet, rp), (c, -(rs + rp)))
        ring = ((r, rr), (planet, -rp), (c, -(rr - rp)))
        return (tuple(t for t in sun if t[0] != GROUND), tuple(t for t in ring if t[0] != GROUND))

    def meshes(self) -> tuple[Mesh, ...]:
        """The stage's 2N meshes as ordinary meshes of the train, each phased by its lag.

        Sun–planet meshes (driver the sun) first, then ring–planet meshes (driver the ring, ``internal``).
        A lag γ (mesh periods: γ_si, or γ_ri + γ_rs) enters as φ − 2πγ, each te_harmonics term as
        φ_n − 2πnγ, and the stiffness wave as ``km_lag`` = γ.

        Returns
        -------
        tuple of gearstudy.gearbox.train.Mesh
        """
        sun_meshes, ring_meshes = [], []
        for i, planet in enumerate(self.planet_names):
            sun_line, ring_line = self.lines(planet)
            for out, side, law, member, z, rb, line, lag, internal in (
                    (sun_meshes, "sun", self.sun_law, self.sun, self.z_sun, self.rb_sun, sun_line,
                     self.sun_phase(i), False),
                    (ring_meshes, "ring", self.ring_law, self.ring, self.z_ring, self.rb_ring, ring_line,
                     self._frac(self.ring_phase(i) + self.ring_sun_phase), True)):
                out.append(Mesh(f"{self.name}.{side}-p{i + 1}", member, planet, z,
                                self.z_planet, rb, self.rb_planet, law.km, law.cm, law.backlash_m, law.em, law.er,
                                law.phi - 2.0 * math.pi * lag, law.km_var, law.contact_ratio, law.module_m,
                                km_lag=lag,  # the stiffness wave follows the same mesh phasing as e(t)
                                te_harmonics=tuple((n, a, p - 2.0 * math.pi * n * lag) for n, a, p in law.te_harmonics),
                                km_harmonics=law.km_harmonics,
                                terms=line, carrier=self.carrier, internal=internal, geometry=law.geometry,
                                derived=law.derived))
        return tuple(sun_meshes + ring_meshes)

    def as_dict(self) -> dict:
        """The stage as a train file's ``planetary`` entry writes it (a law without what its geometry fixed).

        Returns
        -------
        dict
        """
        def law(l):
            d = {k: v for k, v in dataclasses.asdict(l).items()
                 if k not in ("geometry", "derived", "te_harmonics", "km_harmonics") and k not in l.derived}
            if l.te_harmonics:
                d["te_harmonics"] = te_harmonics_as_list(l.te_harmonics)
            if l.km_harmonics:
                d["km_harmonics"] = km_harmonics_as_list(l.km_harmonics)
            if l.geometry:
                d["geometry"] = geometry_as_dict(l.geometry)
            return d
        out = {"name": self.name,
               "sun": {"body": self.sun, "z": self.z_sun, "rb": self.rb_sun},
               "ring": {"body": self.ring, "z": self.z_ring, "rb": self.rb_ring},
               "carrier": {"body": self.carrier, "r": self.r_carrier},
               "planets": {"n": self.n_planets, "z": self.z_planet, "rb": self.rb_planet,
                           **({"blank": block_as_dict(self.planet_blank, BLANK_SPEC)} if self.planet_blank else
                              {"inertia": self.planet_inertia, "mass": self.planet_mass})},
               "meshes": {"sun": law(self.sun_law), "ring": law(self.ring_law)}}
        if self.angles_deg:
            out["planets"]["angles_deg"] = list(self.angles_deg)
        if self.pressure_angle_deg != PRESSURE_ANGLE_DEG:
            out["pressure_angle_deg"] = self.pressure_angle_deg
        if self.sun_sense != 1:
            out["sun_sense"] = self.sun_sense
        return out


# ---------------------------------------------------------------- a stage from a train file

def _known(where: str, entry: dict, allowed) -> None:
    unknown = sorted(set(entry) - set(allowed), key=str)
    if unknown:
        raise InputError(f"{where}.{unknown[0]}: unknown key: allowed {', '.join(allowed)}")


def _mapping(where: str, value) -> dict:
    if not isinstance(value, dict):
        raise InputError(f"{where} must be a mapping, got {type(value).__name__}")
    return value


def _get(where: str, entry: dict, key: str):
    if key not in entry:
        raise InputError(f"{where}.{key}: missing")
    return as_number(entry[key])


def stage_from_mapping(spec, where: str) -> PlanetaryStage:
    """A stage from its train-file entry (docs/trains.md, "Planetary stages").

    Geometry that does not close, or planets that cannot be assembled, is one InputError naming the key.

    Parameters
    ----------
    spec : dict
        ``name`` (non-empty, without ``.`` or ``-``); ``sun``, ``ring`` {body, z, rb}; ``carrier``
        {body, r}; ``planets`` {n, z, rb, inertia, mass, angles_deg}; ``meshes`` {sun, ring}, each a
        law {km, cm, backlash_m, em, er, phi, km_var, contact_ratio, te_harmonics, km_harmonics,
        geometry}; ``pressure_angle_deg`` (deg, > 0 and < 45, default 20). Ranges: z ≥ 3 (whole),
        rb and r > 0 m (left out: from the laws' geometry blocks, the pin radius from the sun mesh's
        centre distance), n 1 to 64, inertia > 0 kg·m², mass ≥ 0 kg, angles_deg n distinct angles in
        [0, 360) deg; the laws' keys as a mesh's.
    where : str
        Names the entry in messages ('train file x: planetary[0]').

    Returns
    -------
    PlanetaryStage

    Raises
    ------
    InputError
        A missing, unknown or out-of-range key; z_ring ≠ z_sun + 2 z_planet; a base radius per tooth
        more than 2 % from the sun's; a pin radius more than 2 % from (rb_sun + rb_planet)/cos α;
        equally spaced planets with (z_sun + z_ring)/n not whole, or an angle ψ with
        (z_sun + z_ring)·ψ/360° not whole; sun, ring and carrier not three different bodies.
    """
    spec = _mapping(where, spec)
    _known(where, spec, STAGE_KEYS)
    name = spec.get("name")
    if not isinstance(name, str) or not name or "." in name or "-" in name:
        raise InputError(f"{where}.name = {name!r}: a non-empty name without '.' or '-' is needed")
    where = f"{where} ({name})"
    members, numbers = {}, {}
    for member, keys in MEMBER_KEYS.items():
        entry = _mapping(f"{where}.{member}", spec.get(member) if member in spec else _missing(where, member))
        _known(f"{where}.{member}", entry, keys)
        body = entry.get("body")
        if not isinstance(body, str) or not body:
            raise InputError(f"{where}.{member}.body = {body!r}: a body of the train or {GROUND!r} is needed")
        members[member] = body
        for key in keys[1:]:
            k = f"{where}.{member}.{key}"
            if key == "z":
                numbers[(member, key)] = check_number(k, _get(f"{where}.{member}", entry, key), 3, True, integer=True)
            elif key not in entry and _has_geometry(spec):  # from the laws' geometry blocks below
                numbers[(member, key)] = None
            else:
                numbers[(member, key)] = check_number(k, _get(f"{where}.{member}", entry, key), 0.0, False, unit="m")
    planets = _mapping(f"{where}.planets", spec.get("planets") if "planets" in spec else _missing(where, "planets"))
    _known(f"{where}.planets", planets, PLANET_KEYS)
    pw = f"{where}.planets"
    n = check_number(f"{pw}.n", _get(pw, planets, "n"), 1, True, 64, True, integer=True)
    z_p = check_number(f"{pw}.z", _get(pw, planets, "z"), 3, True, integer=True)
    rb_p = (None if "rb" not in planets and _has_geometry(spec)
            else check_number(f"{pw}.rb", _get(pw, planets, "rb"), 0.0, False, unit="m"))
    blank = ()
    if "blank" in planets:
        given = [k for k in ("inertia", "mass") if k in planets]
        if given:
            raise InputError(f"{pw}.{given[0]}: given as well as planets.blank, from which it follows: give one of them")
        inertia, mass, blank = blank_from_mapping(f"{pw}.blank", planets["blank"])
    else:
        inertia = check_number(f"{pw}.inertia", _get(pw, planets, "inertia"), 0.0, False, unit="kg·m²")
        mass = check_number(f"{pw}.mass", _get(pw, planets, "mass"), 0.0, True, unit="kg")
    angles = ()
    if "angles_deg" in planets:
        raw = planets["angles_deg"]
        if not isinstance(raw, list) or len(raw) != n:
            raise InputError(f"{pw}.angles_deg must be a list of {n} angles (deg, one per planet), got {raw!r}")
        angles = tuple(check_number(f"{pw}.angles_deg[{i}]", _get(pw, {"a": a}, "a"), 0.0, True, 360.0, False,
                                    unit="deg") for i, a in enumerate(raw))
        if len(set(angles)) != n:
            raise InputError(f"{pw}.angles_deg = {list(angles)}: two planets at one angle")
    alpha = check_number(f"{where}.pressure_angle_deg", _as(spec.get("pressure_angle_deg", PRESSURE_ANGLE_DEG)),
                         0.0, False, 45.0, False, unit="deg")
    laws, centre, geometries = {}, None, {}
    meshes = _mapping(f"{where}.meshes", spec.get("meshes") if "meshes" in spec else _missing(where, "meshes"))
    _known(f"{where}.meshes", meshes, ("sun", "ring"))
    z_s, z_r = numbers[("sun", "z")], numbers[("ring", "z")]
    shifted = all(isinstance(meshes.get(side), dict) and "geometry" in meshes[side] for side in ("sun", "ring"))
    if not shifted and z_r != z_s + 2 * z_p:
        raise InputError(f"{where}.ring.z = {z_r}: the stage does not close: standard gears need z_ring = z_sun + "
                         f"2·z_planet = {z_s + 2 * z_p} (profile-shifted gears: give both meshes a geometry block "
                         f"with their shifts; their working centre distances must then agree)")
    for side in ("sun", "ring"):
        lw = f"{where}.meshes.{side}"
        entry = _mapping(lw, meshes.get(side) if side in meshes else _missing(f"{where}.meshes", side))
        _known(lw, entry, LAW_FILE_KEYS)
        geometry, derived = (), ()
        if "geometry" in entry:
            # the sun–planet mesh: driver the sun; the ring–planet mesh: driver the ring (internal)
            geometry = parse_geometry(f"{lw}.geometry", entry["geometry"])
            member = side
            rb_key = (member, "rb")
            given = {"z_driver": numbers[(member, "z")], "z_driven": z_p, "rb_driver": numbers[rb_key],
                     "rb_driven": rb_p, **{k: _as(entry[k]) for k in ("km", "contact_ratio", "km_var") if k in entry},
                     "km_harmonics": bool(entry.get("km_harmonics"))}
            derived = apply_geometry(lw, given, geometry, internal=side == "ring")
            numbers[rb_key], rb_p = given["rb_driver"], given["rb_driven"]
            entry = {**entry, **{k: given[k] for k in ("km", "contact_ratio", "km_var") if k in given}}
            from gearstudy.gearbox.train import mesh_geometry
            geometries[side] = mesh_geometry(geometry, numbers[(member, "z")], z_p, side == "ring", f"{lw}.geometry")
            if side == "sun":
                centre = geometries[side].centre_distance_m
        values = {}
        for key in LAW_KEYS:
            value = _get(lw, entry, key) if (key in entry or key not in LAW_DEFAULTS) else LAW_DEFAULTS[key]
            _, unit, _, lower, inclusive, upper, upper_inclusive = MESH_SPEC[key]
            if key == "km_var":
                continue
            values[key] = check_number(f"{lw}.{key}", value, lower, inclusive, upper, upper_inclusive, unit)
        kv = _get(lw, entry, "km_var") if "km_var" in entry else 0.0
        values["km_var"] = check_number(f"{lw}.km_var", kv, 0.0, True, 1.0 / (values["contact_ratio"] - 1.0), False)
        te_harmonics = parse_te_harmonics(f"{lw}.te_harmonics", entry["te_harmonics"]) if "te_harmonics" in entry \
            else ()
        km_harmonics = parse_km_harmonics(f"{lw}.km_harmonics", entry["km_harmonics"]) if "km_harmonics" in entry \
            else ()
        if "km_harmonics" in derived:
            km_harmonics = given["km_harmonics"]
        laws[side] = MeshLaw(**values, te_harmonics=te_harmonics, km_harmonics=km_harmonics, geometry=geometry,
                             derived=derived)
    for key, value in (("sun.rb", numbers[("sun", "rb")]), ("ring.rb", numbers[("ring", "rb")]), ("planets.rb", rb_p)):
        if value is None:
            raise InputError(f"{where}.{key}: missing (m; or a geometry block on the {key.split('.')[0].rstrip('s')}'s "
                             f"meshes, from which it follows)")
    if numbers[("carrier", "r")] is None:
        if centre is None:
            raise InputError(f"{where}.carrier.r: missing (m; or a geometry block on meshes.sun, whose centre "
                             f"distance it is)")
        numbers[("carrier", "r")] = centre
    rb_s, rb_r, r_c = numbers[("sun", "rb")], numbers[("ring", "rb")], numbers[("carrier", "r")]
    # ---- geometry that closes
    pitch = rb_s / z_s  # base radius per tooth: the same for gears that mesh
    for key, rb, z in (("planets.rb", rb_p, z_p), ("ring.rb", rb_r, z_r)):
        if abs(rb / z / pitch - 1.0) > GEOMETRY_RTOL:
            raise InputError(f"{where}.{key} = {rb:g} m is out of proportion to the tooth numbers: rb/z must equal "
                             f"the sun's {pitch:.6g} m within {100 * GEOMETRY_RTOL:g} % (rb = {z * pitch:.6g} m), "
                             f"got {rb / z:.6g} m")
    sun_sense = check_number(f"{where}.sun_sense", _as(spec.get("sun_sense", 1)), -1, True, 1, True, integer=True)
    if sun_sense == 0:
        raise InputError(f"{where}.sun_sense = 0: allowed 1 (the sun turns in the θ sense relative to the carrier) "
                         f"or -1 (against it)")
    ring_sun_lag = None
    # standard gears (no shift, z_ring = z_sun + 2 z_planet) keep the standard check and γ_rs
    shifted = shifted and (z_r != z_s + 2 * z_p or any(g.x1 or g.x2 for g in geometries.values()))
    if shifted:
        ring_sun_lag = _close_shifted_stage(where, geometries["sun"], geometries["ring"], r_c, sun_sense)
    else:
        want = (rb_s + rb_p) / math.cos(math.radians(alpha))
        if abs(r_c / want - 1.0) > GEOMETRY_RTOL:
            raise InputError(f"{where}.carrier.r = {r_c:g} m: the pin radius must be (rb_sun + rb_planet)/cos α = "
                             f"{want:.6g} m (α = {alpha:g}°, pressure_angle_deg) within {100 * GEOMETRY_RTOL:g} %")
    # ---- assembly
    if not angles and (z_s + z_r) % n:
        raise InputError(f"{pw}.n = {n}: equally spaced planets cannot be assembled: (z_sun + z_ring)/n = "
                         f"{z_s + z_r}/{n} is not a whole number (give planets.angles_deg, or change n)")
    for i, a in enumerate(angles[1:], 1):
        k = (z_s + z_r) * (a - angles[0]) / 360.0
        if abs(k - round(k)) > 1e-6:
            raise InputError(f"{pw}.angles_deg[{i}] = {a:g}: planet {i + 1} cannot be assembled: "
                             f"(z_sun + z_ring)·ψ/360° = {k:.6g} must be a whole number (ψ from planet 1; "
                             f"steps of {360.0 / (z_s + z_r):.6g}°)")
    # ---- members
    if len({members['sun'], members['ring'], members['carrier']}) != 3:
        raise InputError(f"{where}: sun, ring and carrier must be three different bodies (at most one {GROUND}), "
                         f"got {members['sun']}, {members['ring']}, {members['carrier']}")
    return PlanetaryStage(name=name, sun=members["sun"], ring=members["ring"], carrier=members["carrier"],
                          z_sun=z_s, z_ring=z_r, z_planet=z_p, rb_sun=rb_s, rb_ring=rb_r, rb_planet=rb_p,
                          r_carrier=r_c, n_planets=n, planet_inertia=inertia, planet_mass=mass,
                          sun_law=laws["sun"], ring_law=laws["ring"], angles_deg=angles, pressure_angle_deg=alpha,
                          ring_sun_lag=ring_sun_lag, planet_blank=blank, sun_sense=sun_sense)


def _close_shifted_stage(where: str, sun, ring, r_c: float, sun_sense: int = 1) -> float:
    """Check that a profile-shifted stage closes, and return its γ_rs.

    The sun–planet and ring–planet working centre distances of zero backlash (each from its own
    working pressure angle, ``gearstudy.gearbox.geometry``) must agree with each other and with the
    pin radius r_c: r_c not below either by more than ``CENTRE_DISTANCE_RTOL`` (the rounding of
    printed shifts), nor above by more than ``CLOSURE_RTOL`` (a gap that large is a wrong shift, not
    backlash). The planet's profile shift must be the same in both blocks.

    γ_rs (the ring–planet mesh's lag behind the sun–planet mesh of one planet, periods) from the
    involute geometry: the sun-side and ring-side pitch points lie on one line through the planet's
    centre, on opposite sides; with the sun pushing the planet's flank whose involute starts at
    base-circle angle φ, a tooth passes the sun-side pitch point at φ = inv α_w,sp and the other flank
    the ring-side one at φ' = π − inv α_w,rp, the flanks ψ_b = π/(2 z_p) + 2 x_p tan α_n/z_p + inv α_t
    apart on either side of the tooth's centre line, so

        γ_rs = frac(z_p (inv α_w,sp + inv α_w,rp − 2ψ_b − π)/(2π)),

    frac((z_p + 1)/2) for standard gears (0 or 1/2). That is for the sun turning in the stage's θ
    sense relative to the carrier (``sun_sense`` 1); against it (−1) the planet turns the other way
    and the lag mirrors, frac(−γ_rs) (the same for standard gears). Zero backlash (the pitch-point
    passage as the reference of both meshes).
    """
    from gearstudy.gearbox.geometry import CENTRE_DISTANCE_RTOL, involute as inv

    a_sun, a_ring = sun.zero_backlash_centre_distance_m, ring.zero_backlash_centre_distance_m
    if abs(sun.x2 - ring.x1) > 1e-12:
        raise InputError(f"{where}.meshes: the planet's profile shift is {sun.x2:g} in meshes.sun.geometry.x_driven "
                         f"and {ring.x1:g} in meshes.ring.geometry.x_driven: one planet, one shift")
    lower, upper = max(a_sun, a_ring) * (1.0 - CENTRE_DISTANCE_RTOL), min(a_sun, a_ring) * (1.0 + CLOSURE_RTOL)
    if not lower <= r_c <= upper:
        raise InputError(f"{where}: the stage does not close: the working centre distances of zero backlash are "
                         f"{a_sun * 1e3:.6g} mm (sun–planet) and {a_ring * 1e3:.6g} mm (ring–planet), the pin radius "
                         f"{r_c * 1e3:.6g} mm; allowed: the pin radius at most {CENTRE_DISTANCE_RTOL:g} below the larger "
                         f"and {CLOSURE_RTOL:g} above the smaller (change the shifts or carrier.r)")

    alpha_t = math.radians(sun.transverse_pressure_angle_deg)
    a_ref_sp, a_ref_rp = sun.reference_centre_distance_m, ring.reference_centre_distance_m
    inv_sp = inv(math.acos(a_ref_sp * math.cos(alpha_t) / r_c))   # working pressure angles at the pin radius
    inv_rp = inv(math.acos(a_ref_rp * math.cos(alpha_t) / r_c))
    z_p, x_p = sun.z2, sun.x2
    psi_b = math.pi / (2 * z_p) + 2.0 * x_p * math.tan(math.radians(sun.pressure_angle_deg)) / z_p + inv(alpha_t)
    return PlanetaryStage._frac(sun_sense * z_p * (inv_sp + inv_rp - 2.0 * psi_b - math.pi) / (2.0 * math.pi))


def _has_geometry(spec) -> bool:
    """Some law of the stage has a geometry block (member radii may then be left out)."""
    meshes = spec.get("meshes") if isinstance(spec, dict) else None
    return isinstance(meshes, dict) and any(isinstance(l, dict) and "geometry" in l for l in meshes.values())


def _as(value):
    return as_number(value)


def _missing(where: str, key: str):
    raise InputError(f"{where}.{key}: missing")
