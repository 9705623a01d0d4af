use javelin::*;
fn main() {
    let mut worst = [0.0f64; 5];
    let dts = [0.04, 0.05, 0.0625, 0.08, 0.1];
    for p in inputs::presets() {
        let m = catalog::find(&p.model).unwrap();
        for mname in ["apollo-men-800", "aerodyne-ladies-600", "old-rules-men-800"] {
        let m2 = catalog::find(mname).unwrap();
        for (mm, rel) in [(&m, p.release()), (&m2, p.release())] {
        let reference = flight::simulate(&**mm, &rel, &Default::default(), &flight::Settings { dt_s: 0.0005, ..flight::Settings::summary_only() }).unwrap().summary.range_m;
        for (k, dt) in dts.iter().enumerate() {
            let f = flight::simulate(&**mm, &rel, &Default::default(), &flight::Settings { dt_s: *dt, ..flight::Settings::summary_only() }).unwrap();
            worst[k] = worst[k].max((f.summary.range_m - reference).abs() * 1000.0);
        }}}
    }
    println!("{dts:?}\n{worst:?}");
}
