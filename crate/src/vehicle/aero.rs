//! Aerodynamic force and moment fits of Parker et al. (2007), rigid part (alpha, de in rad).

/// C_L = C_L^a a + C_L^de de + C_L^0;
/// C_D = C_D^a2 a^2 + C_D^a a + C_D^de2 de^2 + C_D^de de + C_D^0;
/// C_M = C_M^a2 a^2 + C_M^a a + C_M^0 + c_e de.
/// Positive de pitches the nose down (c_e < 0), the source's convention.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AeroCoefficients {
    pub cl_alpha: f64,
    pub cl_de: f64,
    pub cl_0: f64,
    pub cd_alpha2: f64,
    pub cd_alpha: f64,
    pub cd_de2: f64,
    pub cd_de: f64,
    pub cd_0: f64,
    pub cm_alpha2: f64,
    pub cm_alpha: f64,
    pub cm_0: f64,
    pub cm_de: f64,
}

impl Default for AeroCoefficients {
    fn default() -> Self {
        AeroCoefficients {
            cl_alpha: 4.6773,
            cl_de: 0.76224,
            cl_0: -0.018714,
            cd_alpha2: 5.8224,
            cd_alpha: -0.045315,
            cd_de2: 0.81993,
            cd_de: 2.7699e-4,
            cd_0: 0.010131,
            cm_alpha2: 6.2926,
            cm_alpha: 2.1335,
            cm_0: 0.18979,
            cm_de: -1.2897,
        }
    }
}

impl AeroCoefficients {
    pub fn lift(&self, alpha: f64, de: f64) -> f64 {
        self.cl_alpha * alpha + self.cl_de * de + self.cl_0
    }

    pub fn drag(&self, alpha: f64, de: f64) -> f64 {
        (self.cd_alpha2 * alpha + self.cd_alpha) * alpha
            + (self.cd_de2 * de + self.cd_de) * de
            + self.cd_0
    }

    pub fn moment(&self, alpha: f64, de: f64) -> f64 {
        (self.cm_alpha2 * alpha + self.cm_alpha) * alpha + self.cm_0 + self.cm_de * de
    }
}
