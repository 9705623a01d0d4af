//! `flight`'s own tests.

use javelin::flight::{Col, SAMPLE_COLUMNS};

#[test]
fn the_columns_are_named_in_the_order_of_the_table() {
    for (i, c) in Col::ALL.iter().enumerate() {
        assert_eq!(*c as usize, i);
        assert_eq!(c.name(), SAMPLE_COLUMNS[i].0);
        assert_eq!(Col::by_name(c.name()), Some(*c));
    }
    assert_eq!((Col::AlphaK.name(), Col::M.unit()), ("alpha_K", "N m"));
}
