//! `screens::title`'s own tests.

use javelin::testing::screens::title::*;

#[test]
fn the_list_window_keeps_the_selection_in_view() {
    assert_eq!(list_window(6, 5), (0, 6));
    for n in [11, 25, 100] {
        for sel in 0..n {
            let (first, shown) = list_window(n, sel);
            assert_eq!(shown, LIST_ROWS);
            assert!(first <= sel && sel < first + shown && first + shown <= n, "{n} {sel}");
        }
    }
}
