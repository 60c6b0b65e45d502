use northfinder_core::NorthFinder;
use northfinder_sim::method::Method;
use northfinder_sim::simulate::Simulator;
use northfinder_sim::Scenario;
fn main() {
    let m = std::env::args().nth(1).unwrap_or("paper".into());
    let method = Method::from_name(&m).unwrap();
    let sc = Scenario::read_path("scenarios/paper.toml".as_ref()).unwrap();
    let sim = Simulator::new(&sc);
    let record = sim.record(1);
    let truth = *sim.truth();
    let config = method.config(truth.site, truth.geometry).unwrap();
    let t = std::time::Instant::now();
    let n: usize = std::env::args().nth(2).map_or(2000, |s| s.parse().unwrap());
    let mut acc = 0.0;
    for _ in 0..n {
        let mut finder = NorthFinder::new(config);
        for s in &record.samples {
            finder.push(std::hint::black_box(*s)).unwrap();
        }
        acc += finder.finish().unwrap().attitude.azimuth;
    }
    let el = t.elapsed().as_secs_f64();
    println!(
        "{m}: {:.1} ns/sample ({:.1} per channel) {acc}",
        el / (n as f64 * 7200.0) * 1e9,
        el / (n as f64 * 7200.0) * 1e9 / 2.0
    );
}
