//! `inputs`'s own tests.

use javelin::inputs::*;

#[test]
fn every_variable_has_help_and_sane_ranges() {
    for v in Var::ALL {
        let s = v.spec();
        assert_eq!(s.key, v.key());
        assert!(s.limits[0] <= s.usual[0] && s.usual[0] < s.usual[1] && s.usual[1] <= s.limits[1], "{v}");
        assert!(!s.plain.is_empty() && !s.science.is_empty());
    }
    assert!(presets().len() >= 5);
    for p in presets() {
        assert!(check_release(&p.release()).is_ok(), "{}", p.name);
    }
}

#[test]
fn limits_follow_docs_inputs_md() {
    let cases = [
        (Var::Speed, 0.0, 'R'),
        (Var::Speed, 0.1, 'C'),
        (Var::Speed, 30.0, 'F'),
        (Var::Speed, 50.0, 'C'),
        (Var::Speed, 50.1, 'R'),
        (Var::Angle, -10.0, 'C'),
        (Var::Angle, -10.5, 'R'),
        (Var::Angle, 80.0, 'C'),
        (Var::Attack, 25.0, 'F'),
        (Var::Attack, 61.0, 'R'),
        (Var::PitchRate, -1000.0, 'C'),
        (Var::PitchRate, 1001.0, 'R'),
        (Var::Height, 0.19, 'R'),
        (Var::Height, 1.8, 'F'),
        (Var::Wind, -8.0, 'F'),
        (Var::Wind, 9.0, 'C'),
        (Var::Wind, 31.0, 'R'),
    ];
    for (var, v, want) in cases {
        let got = match check(var, v) {
            Verdict::Fine => 'F',
            Verdict::Caution(_) => 'C',
            Verdict::Refused(_) => 'R',
        };
        assert_eq!(got, want, "{var} = {v}");
    }
}

#[test]
fn a_non_number_is_refused_with_what_was_expected() {
    let e = parse_value(Var::Speed, "fast").unwrap_err().to_string();
    assert!(e.contains("'fast' is not a number") && e.contains("m/s"), "{e}");
    assert_eq!(parse_value(Var::Attack, " -5 "), Ok(-5.0));
    assert!(parse_value(Var::Attack, "nan").is_err());
}
