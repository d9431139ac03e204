//! The named, dimensionless predictors of the study's models (Eqs. (10)-(15)) and the
//! wider candidate pool the stepwise selection searches.

use crate::error::{FragilityError, Result};
use rockfrag_motions::STANDARD_GRAVITY_M_S2 as G;

/// Everything a predictor may need: the ground motion's IMs and the bridge's parameters.
/// Undefined quantities are `None`; a model that needs one fails with a clear error.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// PGV, m/s.
    pub pgv_m_s: Option<f64>,
    /// PGA, m/s^2.
    pub pga_m_s2: Option<f64>,
    /// PGD, m.
    pub pgd_m: Option<f64>,
    /// CAV, m/s.
    pub cav_m_s: Option<f64>,
    /// CAD, m.
    pub cad_m: Option<f64>,
    /// Arias intensity, m/s.
    pub arias_m_s: Option<f64>,
    /// Velocity intensity, m^2/s.
    pub iv_m2_s: Option<f64>,
    /// Sa(0.2 s), m/s^2.
    pub sa_0p2_m_s2: Option<f64>,
    /// Sa(1.0 s), m/s^2.
    pub sa_1p0_m_s2: Option<f64>,
    /// PSV(0.2 s), m/s.
    pub psv_0p2_m_s: Option<f64>,
    /// PSV(1.0 s), m/s.
    pub psv_1p0_m_s: Option<f64>,
    /// omega_p, rad/s.
    pub omega_p_rad_s: Option<f64>,
    /// omega_v, rad/s.
    pub omega_v_rad_s: Option<f64>,
    /// CAV_2 at the threshold g tan(alpha), m/s.
    pub cav2_m_s: Option<f64>,
    /// Exceedance time of g tan(alpha), s.
    pub t_exceed_s: Option<f64>,
    /// Slenderness alpha, rad.
    pub alpha_rad: Option<f64>,
    /// Frequency parameter f_r, rad/s.
    pub fr_rad_s: Option<f64>,
    /// Column frequency omega_n, rad/s.
    pub omega_n_rad_s: Option<f64>,
    /// Damping ratio zeta_n.
    pub zeta: Option<f64>,
    /// Effective height H_e, m.
    pub he_m: Option<f64>,
    /// Footing mass over the deck mass m_f / m (with the lower half of the column; 0:
    /// the paper's massless footing).
    #[serde(default)]
    pub footing_mass_ratio: Option<f64>,
    /// The footing's rotary inertia about its centroid over m R^2.
    #[serde(default)]
    pub footing_inertia_ratio: Option<f64>,
}

macro_rules! predictors {
    ($( $variant:ident => $name:literal, $doc:literal, |$s:ident| $body:expr ;)*) => {
        /// A predictor of the demand and class models. The `name` is the column name used
        /// in the study's tables and in model files.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
        #[serde(rename_all = "snake_case")]
        pub enum Predictor {
            $( #[doc = $doc] $variant, )*
        }

        impl Predictor {
            /// Every predictor, in a fixed order (the stepwise candidate pool).
            pub const ALL: &'static [Predictor] = &[$(Predictor::$variant),*];

            /// Column name.
            pub fn name(&self) -> &'static str {
                match self { $(Predictor::$variant => $name,)* }
            }

            /// Parses a column name.
            pub fn from_name(name: &str) -> Option<Predictor> {
                match name { $($name => Some(Predictor::$variant),)* _ => None }
            }

            /// Value for `sc`; a missing quantity is an error naming it.
            pub fn value(&self, sc: &Scenario) -> std::result::Result<f64, &'static str> {
                match self {
                    $(Predictor::$variant => {
                        let $s = Q(sc);
                        Ok($body)
                    })*
                }
            }
        }
    };
}

/// Accessors that name the missing quantity.
struct Q<'a>(&'a Scenario);

impl Q<'_> {
    fn get(v: Option<f64>, name: &'static str) -> std::result::Result<f64, &'static str> {
        v.ok_or(name)
    }
    fn pgv(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.pgv_m_s, "pgv_m_s")
    }
    fn pga(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.pga_m_s2, "pga_m_s2")
    }
    fn pgd(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.pgd_m, "pgd_m")
    }
    fn cav(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.cav_m_s, "cav_m_s")
    }
    fn cad(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.cad_m, "cad_m")
    }
    fn arias(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.arias_m_s, "arias_m_s")
    }
    fn iv(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.iv_m2_s, "iv_m2_s")
    }
    fn sa02(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.sa_0p2_m_s2, "sa_0p2_m_s2")
    }
    fn sa10(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.sa_1p0_m_s2, "sa_1p0_m_s2")
    }
    fn psv02(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.psv_0p2_m_s, "psv_0p2_m_s")
    }
    fn psv10(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.psv_1p0_m_s, "psv_1p0_m_s")
    }
    fn wp(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.omega_p_rad_s, "omega_p_rad_s")
    }
    fn wv(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.omega_v_rad_s, "omega_v_rad_s")
    }
    fn cav2(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.cav2_m_s, "cav2_m_s")
    }
    fn texc(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.t_exceed_s, "t_exceed_s")
    }
    fn tan_a(&self) -> std::result::Result<f64, &'static str> {
        Ok(Self::get(self.0.alpha_rad, "alpha_rad")?.tan())
    }
    fn fr(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.fr_rad_s, "fr_rad_s")
    }
    fn wn(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.omega_n_rad_s, "omega_n_rad_s")
    }
    fn zeta(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.zeta, "zeta")
    }
    fn he(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.he_m, "he_m")
    }
    fn mf(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.footing_mass_ratio, "footing_mass_ratio")
    }
    fn inertia(&self) -> std::result::Result<f64, &'static str> {
        Self::get(self.0.footing_inertia_ratio, "footing_inertia_ratio")
    }
}

predictors! {
    LnPgvOverGTanA => "ln_pgv_over_g_tan_a", "ln(PGV / (g tan a)), Eq. (10) (the ratio is in s as printed)", |q| (q.pgv()? / (G * q.tan_a()?)).ln();
    LnFrPgvOverGTanA => "ln_fr_pgv_over_g_tan_a", "ln(f_r PGV / (g tan a)), Eq. (11)", |q| (q.fr()? * q.pgv()? / (G * q.tan_a()?)).ln();
    LnPgvOverWnHe => "ln_pgv_over_wn_he", "ln(PGV / (w_n H_e)), Eqs. (12), (15)", |q| (q.pgv()? / (q.wn()? * q.he()?)).ln();
    LnGTanAOverWn2He => "ln_g_tan_a_over_wn2_he", "ln(g tan a / (w_n^2 H_e)), Eq. (13)", |q| (G * q.tan_a()? / (q.wn()?.powi(2) * q.he()?)).ln();
    LnPgvOverFrHe => "ln_pgv_over_fr_he", "ln(PGV / (f_r H_e)), Eq. (13)", |q| (q.pgv()? / (q.fr()? * q.he()?)).ln();
    LnOmegaVTerm => "ln_omega_v_term", "ln[(w_v / f_r)^0.3 + (f_r / w_v)^0.7], Eq. (14)", |q| ((q.wv()? / q.fr()?).powf(0.3) + (q.fr()? / q.wv()?).powf(0.7)).ln();
    LnTanA => "ln_tan_a", "ln(tan a), Eq. (14)", |q| q.tan_a()?.ln();
    LnFrCav2OverG => "ln_fr_cav2_over_g", "ln(f_r CAV_2 / g), Eq. (14)", |q| (q.fr()? * q.cav2()? / G).ln();
    LnFrPgvOverG => "ln_fr_pgv_over_g", "ln(f_r PGV / g), Eq. (14)", |q| (q.fr()? * q.pgv()? / G).ln();
    LnOmegaPTerm => "ln_omega_p_term", "ln((w_p + w_n) / (w_n w_p)) as printed in Eq. (15) (units of s)", |q| ((q.wp()? + q.wn()?) / (q.wn()? * q.wp()?)).ln();
    LnGOverWn2He => "ln_g_over_wn2_he", "ln(g / (w_n^2 H_e)), Eq. (15)", |q| (G / (q.wn()?.powi(2) * q.he()?)).ln();
    LnZeta => "ln_zeta", "ln(zeta_n), Eq. (15)", |q| q.zeta()?.ln();
    LnPgaOverGTanA => "ln_pga_over_g_tan_a", "ln(PGA / (g tan a))", |q| (q.pga()? / (G * q.tan_a()?)).ln();
    LnSa1OverGTanA => "ln_sa1_over_g_tan_a", "ln(Sa(1.0 s) / (g tan a))", |q| (q.sa10()? / (G * q.tan_a()?)).ln();
    LnSa02OverGTanA => "ln_sa02_over_g_tan_a", "ln(Sa(0.2 s) / (g tan a))", |q| (q.sa02()? / (G * q.tan_a()?)).ln();
    LnPsv1OverWnHe => "ln_psv1_over_wn_he", "ln(PSV(1.0 s) / (w_n H_e))", |q| (q.psv10()? / (q.wn()? * q.he()?)).ln();
    LnPsv02OverWnHe => "ln_psv02_over_wn_he", "ln(PSV(0.2 s) / (w_n H_e))", |q| (q.psv02()? / (q.wn()? * q.he()?)).ln();
    LnPgaOverWn2He => "ln_pga_over_wn2_he", "ln(PGA / (w_n^2 H_e))", |q| (q.pga()? / (q.wn()?.powi(2) * q.he()?)).ln();
    LnPgdOverHe => "ln_pgd_over_he", "ln(PGD / H_e)", |q| (q.pgd()? / q.he()?).ln();
    LnCavOverPgv => "ln_cav_over_pgv", "ln(CAV / PGV)", |q| (q.cav()? / q.pgv()?).ln();
    LnFrCavOverG => "ln_fr_cav_over_g", "ln(f_r CAV / g)", |q| (q.fr()? * q.cav()? / G).ln();
    LnCadOverHe => "ln_cad_over_he", "ln(CAD / H_e)", |q| (q.cad()? / q.he()?).ln();
    LnAriasFrOverG => "ln_arias_fr_over_g", "ln(I_A f_r / g) (dimensionless)", |q| (q.arias()? * q.fr()? / G).ln();
    LnIvWnOverPgv2 => "ln_iv_wn_over_pgv2", "ln(I_V w_n / PGV^2)", |q| (q.iv()? * q.wn()? / q.pgv()?.powi(2)).ln();
    LnOmegaPOverWn => "ln_omega_p_over_wn", "ln(w_p / w_n)", |q| (q.wp()? / q.wn()?).ln();
    LnOmegaVOverFr => "ln_omega_v_over_fr", "ln(w_v / f_r)", |q| (q.wv()? / q.fr()?).ln();
    LnOmegaVOverWn => "ln_omega_v_over_wn", "ln(w_v / w_n)", |q| (q.wv()? / q.wn()?).ln();
    LnPgaOverPgvWn => "ln_pga_over_pgv_wn", "ln(PGA / (PGV w_n))", |q| (q.pga()? / (q.pgv()? * q.wn()?)).ln();
    LnPgvOverPgdWn => "ln_pgv_over_pgd_wn", "ln(PGV / (PGD w_n))", |q| (q.pgv()? / (q.pgd()? * q.wn()?)).ln();
    LnFrTExceed => "ln_fr_t_exceed", "ln(f_r t_exceed)", |q| (q.fr()? * q.texc()?).ln();
    LnWnOverFr => "ln_wn_over_fr", "ln(w_n / f_r)", |q| (q.wn()? / q.fr()?).ln();
    LnOmegaPOverFr => "ln_omega_p_over_fr", "ln(w_p / f_r) (issue 39: the pulse against the rocking frequency)", |q| (q.wp()? / q.fr()?).ln();
    LnRestitution => "ln_restitution", "ln(1 - 1.5 sin^2 a): the rigid block's restitution of angular velocity at an impact (Housner 1963), the energy an impact takes growing with alpha", |q| (1.0 - 1.5 * q.tan_a()?.atan().sin().powi(2)).ln();
    LnOnePlusMfOverM => "ln_one_plus_mf_over_m", "ln(1 + m_f / m): the footing's weight adds to the restoring moment about the corner, (m + m_f) g b against m g b, so that a low footing lifts off at about g tan(a) (1 + m_f / m) (issue 39)", |q| (1.0 + q.mf()?).ln();
    LnIfOverMR2 => "ln_if_over_m_r2", "ln(I_f / (m R^2)): the footing's rotary inertia about its centroid against the deck's about the pivot, which slows the rocking and takes energy at impacts (issue 39)", |q| q.inertia()?.ln();
}

/// Evaluates `p` for `sc`, mapping a missing quantity to [`FragilityError::MissingQuantity`]
/// and a non-finite value to [`FragilityError::NonFinitePredictor`].
pub fn evaluate(p: Predictor, sc: &Scenario, model: &str) -> Result<f64> {
    let v = p.value(sc).map_err(|quantity| FragilityError::MissingQuantity {
        model: model.to_string(),
        predictor: p.name().to_string(),
        quantity,
    })?;
    if v.is_finite() { Ok(v) } else { Err(FragilityError::NonFinitePredictor { predictor: p.name().to_string() }) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The issue-39 predictors by hand: at alpha = pi/15, sin^2(pi/15) = 0.043227,
    /// 1 - 1.5 x 0.043227 = 0.935159, ln = -0.067039; w_p = 2.2 rad/s against f_r =
    /// 1.1 rad/s: ln 2 = 0.693147.
    #[test]
    fn restitution_and_pulse_ratio_by_hand() {
        let sc = Scenario {
            alpha_rad: Some(std::f64::consts::PI / 15.0),
            omega_p_rad_s: Some(2.2),
            fr_rad_s: Some(1.1),
            ..Scenario::default()
        };
        let s2 = (std::f64::consts::PI / 15.0).sin().powi(2);
        assert!((s2 - 0.043227).abs() < 1e-6);
        let r = Predictor::LnRestitution.value(&sc).unwrap();
        assert!((r - (1.0 - 1.5 * s2).ln()).abs() < 1e-14 && (r + 0.067039).abs() < 1e-6, "{r}");
        let w = Predictor::LnOmegaPOverFr.value(&sc).unwrap();
        assert!((w - 2f64.ln()).abs() < 1e-14);
        assert_eq!(Predictor::from_name("ln_restitution"), Some(Predictor::LnRestitution));
    }

    /// The footing predictors by hand: m_f / m = 0.0873 gives ln 1.0873 = 0.083698;
    /// I_f / (m R^2) = 0.00125 gives ln = -6.684612; a massless footing's inertia term
    /// is undefined (ln 0), never a silent number.
    #[test]
    fn footing_predictors_by_hand() {
        let sc =
            Scenario { footing_mass_ratio: Some(0.0873), footing_inertia_ratio: Some(0.00125), ..Scenario::default() };
        let m = Predictor::LnOnePlusMfOverM.value(&sc).unwrap();
        assert!((m - 0.083698).abs() < 1e-6, "{m}");
        let i = Predictor::LnIfOverMR2.value(&sc).unwrap();
        assert!((i + 6.684612).abs() < 1e-6, "{i}");
        assert_eq!(Predictor::LnIfOverMR2.value(&Scenario::default()), Err("footing_inertia_ratio"));
        let massless = Scenario { footing_mass_ratio: Some(0.0), footing_inertia_ratio: Some(0.0), ..sc };
        assert_eq!(Predictor::LnOnePlusMfOverM.value(&massless), Ok(0.0));
        assert!(evaluate(Predictor::LnIfOverMR2, &massless, "t").is_err());
    }

    /// A model file names each predictor as the tables and the reports do: the serde
    /// name of every variant is its column name.
    #[test]
    fn model_files_and_tables_use_one_name() {
        for p in Predictor::ALL {
            assert_eq!(ron::to_string(p).unwrap(), p.name(), "{p:?}");
            assert_eq!(Predictor::from_name(p.name()), Some(*p));
        }
    }
}
