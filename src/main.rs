fn main() {
    let m = javelin::catalog::find("apollo-men-800").unwrap();
    for (name, r) in [("apollo-men-800", (30.0, 1.8)), ("aerodyne-ladies-600", (25.0, 1.7)), ("old-rules-men-800", (30.0, 1.8))] {
        let m = javelin::catalog::find(name).unwrap();
        let rel = javelin::flight::Release { speed_mps: r.0, height_m: r.1, ..Default::default() };
        for dt in [0.04, 0.02, 0.001] {
            let f = javelin::flight::simulate(&*m, &rel, &Default::default(), &javelin::flight::Settings { dt_s: dt, ..Default::default() }).unwrap();
            println!("{name} dt {dt}: {:?}", f.summary);
        }
    }
    let _ = m;
}
