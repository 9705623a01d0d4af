//! `rules`'s own tests.

use javelin::rules::*;

#[test]
fn the_shipped_rules_parse_with_ranges_in_order() {
    let all = all();
    assert_eq!(all.len(), 5);
    for r in all {
        for [lo, hi] in [r.length_m, r.cg_from_tip_m, r.diameter_m] {
            assert!(lo < hi, "{}", r.key);
        }
        assert!(r.cg_from_tip_m[1] < r.length_m[0]);
    }
    assert_eq!(find("men-800").unwrap().cg_from_tip_m, [0.90, 1.06]);
    assert_eq!(find("women-600").unwrap().length_m, [2.20, 2.30]);
}
