"""rockfrag: seismic fragility of single-column highway bridges with rocking isolation.

Accelerations are in g (as in PEER AT2 files); everything else is SI with the unit in
the name (``pgv_m_s``, ``omega_n`` in rad/s). Tables are pandas DataFrames with the
columns of the ``rockfrag`` binary's CSV output, and every number is the binary's.

Errors: ``FileNotFoundError`` / ``OSError`` for files, ``ValueError`` for bad values
(NaN in an array, a negative time step, an unknown model name, an unphysical
parameter), ``TypeError`` for arguments of the wrong kind; ``RuntimeError`` would be a
bug in rockfrag. Long calls release the GIL and run in parallel inside.
"""

from os import PathLike
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt
import pandas as pd

__version__: str

_Path = Union[str, PathLike[str]]
_Array = Union[npt.ArrayLike, "Record"]

class Record:
    """A ground-acceleration record."""

    @staticmethod
    def from_array(acc_g: npt.ArrayLike, dt: float, name: str = "array") -> "Record":
        """A record of accelerations ``acc_g`` (g) sampled every ``dt`` seconds
        (at least 2 finite samples)."""
    @property
    def acc_g(self) -> npt.NDArray[np.float64]:
        """Ground acceleration, g (a new array on each access)."""
    @property
    def acc_m_s2(self) -> npt.NDArray[np.float64]:
        """Ground acceleration, m/s^2."""
    @property
    def dt(self) -> float:
        """Time step, s."""
    @property
    def npts(self) -> int:
        """Number of samples."""
    @property
    def duration_s(self) -> float:
        """Duration (npts - 1) dt, s."""
    @property
    def name(self) -> str:
        """The record's name (its file name when read from a file)."""
    @property
    def header(self) -> dict[str, Any]:
        """Header metadata: ``lines``, ``event``, ``station``, ``component``, ``unit``;
        for the embedded suite also ``set`` and ``magnitude``."""
    def scaled(self, factor: float) -> "Record":
        """The record multiplied by ``factor`` (> 0)."""
    def write_at2(self, path: _Path, description: Optional[str] = None) -> None:
        """Writes a PEER AT2 file (g, ten significant digits)."""
    def __len__(self) -> int: ...

def read_record(path: _Path) -> Record:
    """Reads a PEER record (AT2 of any NGA header style, optionally ``.gz``)."""

def embedded_suite() -> list[Record]:
    """The 100 horizontal components of the FEMA P695 far-field and near-field sets."""

def ims(acc_g: _Array, dt: Optional[float] = None, threshold_g: float = 0.1) -> dict[str, Optional[float]]:
    """Every intensity measure of the study, keyed as the columns of ``rockfrag ims
    --csv``: ``npts``, ``dt_s``, ``duration_s``, ``pga_g``, ``pgv_m_s``, ``pgd_m``,
    ``cav_m_s``, ``cad_m``, ``arias_m_s``, ``iv_m2_s``, ``sa_0p2_g``, ``sa_1p0_g``,
    ``psv_0p2_m_s``, ``psv_1p0_m_s``, ``omega_p_rad_s``, ``omega_v_rad_s``,
    ``pga_over_pgv_1_s``, ``pgv_over_pgd_1_s``, ``cav2_m_s``, ``t_exceed_s`` (None where
    not finite). ``acc_g`` in g with its
    step ``dt`` (s), or a ``Record``. ``threshold_g``: the CAV_2 threshold, g."""

def spectrum(
    acc_g: _Array,
    dt: Optional[float] = None,
    periods: Optional[npt.ArrayLike] = None,
    zeta: float = 0.05,
) -> dict[str, npt.NDArray[np.float64]]:
    """Linear elastic response spectrum (Nigam-Jennings): ``period_s``, ``sd_m``,
    ``psv_m_s``, ``psa_g``. ``periods`` (s) None: 200 periods log-spaced 0.05-5 s."""

def synth(
    model: str,
    magnitude: float,
    rrup_km: float,
    vs30: float,
    n: int = 1,
    seed: int = 1,
    fault: str = "strike-slip",
    pulse: str = "auto",
    dt: float = 0.005,
    ztor_km: float = 0.0,
    s_or_d_km: float = 0.0,
    theta_or_phi_deg: float = 0.0,
    calibrate: Optional[str] = None,
) -> Tuple[list[Record], pd.DataFrame]:
    """``n`` stochastic motions of a scenario (``model`` far-field: Rezaeian and Der
    Kiureghian 2010; near-fault: Dabaghi and Der Kiureghian 2017, 2018), M, R_rup (km),
    V_s30 (m/s), as ``rockfrag synth``: the records and the ``motions.csv`` table.
    ``calibrate="bssa14"`` (or ``"ask14"``, far field only) scales the Arias-intensity
    median to the model, as ``rockfrag synth --calibrate``."""

def simulate_rocking(
    acc_g: _Array,
    dt: Optional[float] = None,
    omega_n: Optional[float] = None,
    zeta: Optional[float] = None,
    he: Optional[float] = None,
    b: Optional[float] = None,
    *,
    alpha: Optional[float] = None,
    size_r: Optional[float] = None,
    impact_rule: str = "contact",
    scale: float = 1.0,
    history: bool = False,
    column: str = "flexible",
    tail_s: float = 30.0,
    footing_mass_ratio: float = 0.0,
    footing_inertia_ratio: Optional[float] = None,
    footing_height: Optional[float] = None,
) -> dict[str, Any]:
    """The 2-DOF flexible rocking bridge (Eqs. 1-4): column frequency ``omega_n``
    (rad/s), damping ratio ``zeta``, effective height ``he`` (m) and footing half-width
    ``b`` (m), or ``alpha`` (rad) and ``size_r`` (m). ``impact_rule``: contact, rigid or
    udot; ``column``: flexible or rigid. Returns the keys of ``rockfrag simulate
    --json`` (``class``, ``u_max_m``, ``theta_max_rad``, ``impacts``, ...), plus a
    ``history`` DataFrame (``t_s, u_m, theta_rad, u_dot_m_s, theta_dot_rad_s, pivot``)
    with ``history=True``."""

def simulate_fixed_base(
    acc_g: _Array,
    dt: Optional[float] = None,
    omega_n: Optional[float] = None,
    zeta: Optional[float] = None,
    he: Optional[float] = None,
    uy: Optional[float] = None,
    post_yield: Optional[float] = None,
    *,
    hysteresis: str = "bilinear",
    scale: float = 1.0,
    tail_s: float = 30.0,
    column: str = "sdof",
    section: Optional[_Path] = None,
    height_m: Optional[float] = None,
    mass_kg: Optional[float] = None,
    axial_load_kn: Optional[float] = None,
    p_delta: bool = True,
) -> dict[str, Any]:
    """The as-built fixed-base column, as ``rockfrag simulate --fixed-base --json``.
    ``column="sdof"``: omega_n (rad/s), zeta, he (m), uy (m), post_yield, hysteresis
    (bilinear or degrading). ``column="fibre"``: the fibre beam-column with P-Delta of
    a ``ColumnSection`` RON file, height_m (m), mass_kg (kg), zeta, axial_load_kn (kN,
    default the deck weight). At most 10 s of free vibration follow the motion."""

def sample_population(
    n: Optional[int] = None, seed: Optional[int] = None, config: Optional[_Path] = None
) -> pd.DataFrame:
    """The Latin-hypercube bridge population (Table 1) with derived properties, the
    columns of ``rockfrag sample --csv``. ``config``: a PopulationConfig RON file."""

def fragility(
    models: str = "study",
    alpha: Optional[float] = None,
    pgv: Union[None, str, npt.ArrayLike] = None,
    *,
    fr: Optional[float] = None,
    omega_n: Optional[float] = None,
    zeta: Optional[float] = None,
    omega_p: Optional[float] = None,
    omega_v: Optional[float] = None,
    cav2: Optional[float] = None,
    method: str = "closed-form",
    samples: int = 1000000,
    seed: int = 1,
    independent_levels: bool = False,
) -> pd.DataFrame:
    """Fragility curves by total probability (Eqs. 5-7), the columns of ``rockfrag
    fragility --csv``. ``models``: paper, paper_corrected or a models RON file;
    ``pgv``: "FROM:TO:N" (m/s, log-spaced; default 0.02:2.0:50) or levels; the bridge
    (alpha rad, fr rad/s, omega_n rad/s, zeta, omega_p rad/s, omega_v rad/s, cav2 m/s)
    defaults to Fig. 21's. ``method``: closed-form or monte-carlo."""

def gmm(
    model: str,
    magnitude: float,
    rrup_km: float,
    vs30: float,
    periods: Optional[Sequence[float]] = None,
    *,
    rjb_km: Optional[float] = None,
    rx_km: Optional[float] = None,
    ztor_km: float = 0.0,
    dip_deg: float = 90.0,
    fault: str = "strike-slip",
) -> pd.DataFrame:
    """NGA-West2 medians and total ln standard deviations, the columns of ``rockfrag
    gmm --csv`` (im, period_s, median, ln_std): a pga row (g), a pgv row (m/s) and one sa
    row (g) per period (s; default the 22 ASK14 periods). ``model``: bssa14 or ask14;
    distances in km, vs30 in m/s; R_JB and R_x default to R_rup; ``fault``: strike-slip,
    reverse, normal (or unspecified for bssa14). Out-of-range input raises ValueError."""

def conditional_spectrum(
    model: str,
    magnitude: float,
    rrup_km: float,
    vs30: float,
    conditioning_period: float,
    epsilon: float = 0.0,
    periods: Optional[Sequence[float]] = None,
    *,
    rjb_km: Optional[float] = None,
    rx_km: Optional[float] = None,
    ztor_km: float = 0.0,
    dip_deg: float = 90.0,
    fault: str = "strike-slip",
) -> pd.DataFrame:
    """The conditional mean spectrum and its standard deviation (Baker 2011) given
    ``epsilon`` at ``conditioning_period`` (s, added to the periods): columns period_s,
    mean_ln_sa_g, sd_ln_sa, the target-spectrum format of ``rockfrag select``."""

class StudyResult:
    """A study written to a directory."""

    @property
    def out_dir(self) -> str: ...
    @property
    def failures(self) -> int: ...
    @property
    def cases(self) -> pd.DataFrame:
        """``cases.csv``."""
    @property
    def motions(self) -> pd.DataFrame:
        """``motions.csv``."""
    @property
    def summary(self) -> Optional[dict[str, Any]]:
        """``summary.json`` (None with ``cases_only``)."""
    @property
    def report_path(self) -> Optional[str]:
        """``report.md`` (None with ``cases_only``)."""

class Study:
    """The paper's study: ``Study()`` the default, ``Study("my.ron")`` a RON file,
    ``Study({"n_bridges": 40})`` the default with these fields changed."""

    def __init__(self, config: Union[None, _Path, dict[str, Any]] = None) -> None: ...
    @property
    def config(self) -> dict[str, Any]:
        """The resolved configuration."""
    def to_ron(self) -> str:
        """The configuration as RON (``study_config.ron``)."""
    def run(
        self,
        out_dir: _Path,
        progress: bool = True,
        resume: bool = False,
        keep_going: bool = False,
        cases_only: bool = False,
        overwrite: bool = False,
    ) -> StudyResult:
        """Runs the study into ``out_dir`` as ``rockfrag study --out`` (progress on
        stderr); a directory holding a study of another configuration is refused
        unless ``overwrite``."""

def assess(
    out_dir: _Path,
    bridge: str = "fig21",
    motions: str = "fema-p695",
    records: Optional[int] = None,
    stripes: str = "pgv:0.1:2.0:10",
    alphas: str = "pi/30:pi/8:8",
    impact_rule: str = "contact",
    asbuilt: str = "fibre",
    integration: str = "hinge",
    rocking_column: str = "hysteretic",
    models: Optional[str] = None,
    hazard: str = "example",
    bootstrap: int = 500,
    seed: int = 1,
    export: list[str] = ...,
    scale_min: float = 0.2,
    scale_max: float = 5.0,
    population: Optional[str] = None,
    massless_footing: bool = False,
    tolerance: float = 0.01,
    overwrite: bool = False,
    strict: bool = False,
    site: Optional[str] = None,
    rupture: Optional[str] = None,
    ruptures: Optional[str] = None,
    gmm: str = "bssa14",
    per_stripe: int = 40,
    site_scale_min: float = 0.5,
    site_scale_max: float = 2.0,
    site_compare: str = "fema-p695,paper-like",
) -> dict[str, Any]:
    """`rockfrag assess` into `out_dir` (the binary's files and report); returns
    decision.json as a dict. With `site` ("LON,LAT[,VS30]") and `rupture` (an NRML
    rupture file), the stripes are selected for the site (`rockfrag assess --site`;
    `site.json` and `site.md` beside the others). Bad input raises ValueError before
    any analysis."""
    ...

def portfolio_scenario(
    out_dir: _Path,
    inventory: _Path,
    rupture: _Path,
    fragility: list[_Path],
    gmm: str = "bssa14",
    correlation: str = "jb2009",
    vs30_clustering: bool = False,
    truncation: Optional[float] = None,
    fields: int = 10000,
    seed: int = 42,
    cluster_km: str = "auto",
    retrofit: Optional[_Path] = None,
    vs30: Optional[float] = None,
    taxonomy: Optional[str] = None,
    cost_ratios: Optional[list[float]] = None,
    write_fields: bool = False,
) -> dict[str, Any]:
    """`rockfrag portfolio scenario` into `out_dir` (the binary's files); returns
    summary.json as a dict. Bad input raises ValueError before any field."""
    ...

def portfolio_risk(
    out_dir: _Path,
    ruptures: _Path,
    inventory: _Path,
    fragility: list[_Path],
    gmm: str = "bssa14",
    correlation: str = "jb2009",
    vs30_clustering: bool = False,
    truncation: Optional[float] = None,
    fields: int = 10000,
    seed: int = 42,
    cluster_km: str = "auto",
    retrofit: Optional[_Path] = None,
    vs30: Optional[float] = None,
    taxonomy: Optional[str] = None,
    cost_ratios: Optional[list[float]] = None,
) -> dict[str, Any]:
    """`rockfrag portfolio risk` into `out_dir`; returns risk_summary.json as a dict."""
    ...

def read_cases(path: _Path) -> pd.DataFrame:
    """A study's ``cases.csv`` (checked by rockfrag's typed reader) or ``cases.parquet``
    (through pandas and pyarrow)."""
