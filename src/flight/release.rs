//! The release: the thrower's speed/angle relation, the six release variables, and the technique.

use serde::Serialize;

/// The thrower's release speed at angle `psi_deg` given the nominal speed `vn_mps` at 35 deg
/// (Viitasalo and Korjus 1988, as refitted in the paper).
pub fn speed_angle_relation(vn_mps: f64, psi_deg: f64) -> f64 {
    vn_mps - 0.02825 * (psi_deg - 35.0) - 0.00223 * (psi_deg * psi_deg - 35.0 * 35.0)
}

/// What a release's speed is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedKind {
    /// The thrower's nominal speed VN at 35 deg: the speed/angle relation gives VK(0) at psi(0).
    #[default]
    Nominal,
    /// The release speed VK(0) itself (measured, or the relation switched off).
    AtRelease,
}

/// The release: the paper's R = R(VN, psi(0), alpha_K(0), q(0), z(0), Vw).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Release {
    /// The speed, m/s: what it is says `speed_kind`.
    pub speed_mps: f64,
    /// Whether `speed_mps` is the thrower's VN (the speed/angle relation gives VK(0)) or VK(0) itself.
    pub speed_kind: SpeedKind,
    /// Release angle psi(0): direction of the CG velocity relative to earth, deg.
    pub angle_deg: f64,
    /// Attack angle alpha_K(0): javelin axis minus release angle, deg.
    pub attack_deg: f64,
    /// Pitch rate q(0), nose-up positive, deg/s.
    pub pitch_rate_dps: f64,
    /// CG height z(0), m.
    pub height_m: f64,
    /// Wind at 1 m height, tailwind positive, m/s.
    pub wind_mps: f64,
}

impl Default for Release {
    fn default() -> Self {
        Release {
            speed_mps: 30.0,
            speed_kind: SpeedKind::Nominal,
            angle_deg: 35.0,
            attack_deg: 0.0,
            pitch_rate_dps: 0.0,
            height_m: 1.8,
            wind_mps: 0.0,
        }
    }
}

/// How a thrower releases the javelin, apart from how fast and from where: the three variables the
/// optimiser searches, psi(0), alpha_K(0) and q(0).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Technique {
    /// Release angle psi(0), deg.
    pub angle_deg: f64,
    /// Attack angle alpha_K(0), deg.
    pub attack_deg: f64,
    /// Pitch rate q(0), deg/s.
    pub pitch_rate_dps: f64,
}

impl Release {
    /// This release's technique.
    pub fn technique(&self) -> Technique {
        Technique { angle_deg: self.angle_deg, attack_deg: self.attack_deg, pitch_rate_dps: self.pitch_rate_dps }
    }

    /// This release with technique `t` (speed, height and wind kept).
    pub fn with_technique(self, t: Technique) -> Release {
        Release { angle_deg: t.angle_deg, attack_deg: t.attack_deg, pitch_rate_dps: t.pitch_rate_dps, ..self }
    }

    /// The release in one line, as the command line and the screens give it: `VN 30.00 m/s -> VK(0) 30.00
    /// m/s, psi(0) 35.0 deg, ...`, or `VK(0) given 28.00 m/s, ...` with the speed/angle relation off.
    pub(crate) fn describe(&self) -> String {
        let speed = if self.speed_kind == SpeedKind::Nominal {
            format!("VN {:.2} m/s -> VK(0) {:.2} m/s", self.speed_mps, self.release_speed_mps())
        } else {
            format!("VK(0) given {:.2} m/s", self.speed_mps)
        };
        format!(
            "{speed}, psi(0) {:.1} deg, alpha_K(0) {:.1} deg, q(0) {:.1} deg/s, z(0) {:.2} m, wind {:.1} m/s",
            self.angle_deg, self.attack_deg, self.pitch_rate_dps, self.height_m, self.wind_mps
        )
    }

    /// VK(0), the CG speed relative to earth at release.
    pub fn release_speed_mps(&self) -> f64 {
        match self.speed_kind {
            SpeedKind::Nominal => speed_angle_relation(self.speed_mps, self.angle_deg),
            SpeedKind::AtRelease => self.speed_mps,
        }
    }
}
