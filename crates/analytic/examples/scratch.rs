use etact_actuator::{Design, Medium, Params};
use etact_analytic::AnalyticModel;
fn main() {
    for (name, mut p) in [("V", Params::paper_v()), ("Z", Params::paper_z())] {
        for medium in [Medium::Vacuum, Medium::Air] {
            p.environment.medium = medium;
            let d = Design::new(&p).unwrap();
            let mut m = AnalyticModel::new(&d).unwrap();
            let t = std::time::Instant::now();
            let s = m.summary(10);
            let el = t.elapsed();
            println!("{name} {medium:?}: {:#?} in {el:?}", s);
            let samp = m
                .samples(&[0.0, 1e-6, 1e-4, 1e-3, 8e-3, 8.001e-3, 16e-3])
                .unwrap();
            for x in &samp {
                println!("{:?}", x);
            }
            println!("modes {}", m.mode_count());
        }
    }
}
