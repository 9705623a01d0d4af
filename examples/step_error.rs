//! The step's error: for each bundled javelin and step, the worst range error over 729 typical releases
//! (VN 20-33 m/s, psi 20-44 deg, alpha_K -6-14 deg, q -20-20 deg/s) against RK4 at 0.5 ms. The tables are
//! linear in alpha, so the error falls more slowly than h^4: this is what fixes the default step (0.05 s).
use javelin::catalog;
use javelin::flight::{Environment, Release, Settings, simulate};
fn main() {
    let env = Environment::default();
    for (name, _) in catalog::BUNDLED {
        let model = catalog::bundled(name).unwrap();
        for dt in [0.04, 0.05, 0.0625, 0.08, 0.1, 0.125] {
            let mut worst: f64 = 0.0;
            let mut n = 0;
            for a in 0..9 {
                for k in 0..9 {
                    for q in 0..3 {
                        for vn in [20.0, 28.0, 33.0] {
                            let r = Release {
                                speed_mps: vn,
                                angle_deg: 20.0 + 3.0 * a as f64,
                                attack_deg: -6.0 + 2.5 * k as f64,
                                pitch_rate_dps: -20.0 + 20.0 * q as f64,
                                ..Release::default()
                            };
                            let s = Settings { dt_s: dt, ..Settings::summary_only() };
                            let c = Settings { dt_s: 0.0005, ..Settings::summary_only() };
                            if let (Ok(f), Ok(g)) = (simulate(&*model, &r, &env, &s), simulate(&*model, &r, &env, &c))
                                && f.summary.first_contact == g.summary.first_contact
                            {
                                worst = worst.max((f.summary.range_m - g.summary.range_m).abs());
                                n += 1;
                            }
                        }
                    }
                }
            }
            println!("{name} dt {dt}: worst {:.4} mm over {n}", worst * 1000.0);
        }
    }
}
