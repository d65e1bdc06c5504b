//! `cargo bench --bench surface`: time to generate WM surfaces up to 1024 × 1024 (M = 10, f_max = 10).
fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    println!("{:<12} {:>12} {:>12} {:>12}", "grid", "seconds", "spread", "rel. error");
    for r in roughcontact::bench::surface::surface_generation(quick) {
        println!("{:<12} {:>12.4e} {:>12.2e} {:>12.2e}", r.parameter, r.seconds, r.seconds_spread, r.error);
    }
}
