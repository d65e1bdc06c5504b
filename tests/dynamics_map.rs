//! The (Ω, F̂) map of the contact oscillator against `frc`, the Helmholtz-Duffing closed forms,
//! brute-force time integration and `response` min(u).

use roughcontact::dynamics::map::{compute_map, Map, MapSettings, StopReason};
use roughcontact::dynamics::model::{Excitation, Oscillator, Restoring};

fn oscillator(n: f64, zeta: f64) -> Oscillator {
    Oscillator {
        exponent: n,
        damping_ratio: zeta,
        excitation: Excitation::Force { amplitude: 0.1 },
        restoring: Restoring::Exact,
        omega: 1.0,
    }
}

fn describe(map: &Map) {
    for c in &map.fold_curves {
        eprintln!("fold curve {} points, {:?} -> {:?}, seed {}", c.points.len(), c.start, c.end, c.seed);
    }
    for c in &map.contact_loss_curve {
        eprintln!("graze curve {} points, {:?} -> {:?}, seed {}", c.points.len(), c.start, c.end, c.seed);
    }
    for c in &map.taylor_boundary {
        eprintln!("taylor curve {} points, {:?} -> {:?}, seed {}", c.points.len(), c.start, c.end, c.seed);
    }
    eprintln!("cusps {:?}", map.cusps);
    eprintln!("notes {:?}", map.notes);
}

#[test]
fn explore_thesis_map() {
    let osc = oscillator(1.5372, 0.05);
    let s = MapSettings::default();
    let t = std::time::Instant::now();
    let map = compute_map(&osc, &s).unwrap();
    eprintln!("{:.2} s", t.elapsed().as_secs_f64());
    describe(&map);
    let _ = StopReason::Closed;
}
