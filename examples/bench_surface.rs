//! Same as `cargo bench --bench surface` but in the dev profile (opt-level 2): `cargo run --example bench_surface`.
fn main() {
    for r in roughcontact::bench::surface::surface_generation(false) {
        println!("{:<12} {:>12.4e} s  spread {:>10.2e}  rel. error {:>10.2e}", r.parameter, r.seconds, r.seconds_spread, r.error);
    }
}
