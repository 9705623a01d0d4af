//! `throws`'s own tests.

use javelin::throws::*;

#[test]
fn nominal_speed_inverts_the_relation() {
    for psi in [-10.0, 20.0, 35.0, 47.5, 80.0] {
        for vk in [5.0, 22.3, 31.0] {
            let vn = nominal_speed(vk, psi);
            assert!((javelin::flight::speed_angle_relation(vn, psi) - vk).abs() < 1e-12);
        }
    }
}
