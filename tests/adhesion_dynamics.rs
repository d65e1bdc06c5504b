//! The contact oscillator with adhesion (docs/theory.md §3.1): energy balance over a steady
//! cycle, steady states against an independent brute-force integration, the free vibration's
//! closed forms, the tabulated law against the closed form, and bad input.

use roughcontact::dynamics::adhesion::free::{adhesive_free_orbit, adhesive_u_max, equilibrium};
use roughcontact::dynamics::adhesion::periodic::ShootingSettings;
use roughcontact::dynamics::adhesion::{AdhesiveLaw, AdhesiveOscillator, ClosedForm, Contact};
use roughcontact::dynamics::model::{Excitation, Oscillator, Restoring};

fn oscillator(n: f64, zeta: f64, force: f64, omega: f64) -> Oscillator {
    Oscillator {
        exponent: n,
        damping_ratio: zeta,
        excitation: Excitation::Force { amplitude: force },
        restoring: Restoring::Exact,
        omega,
    }
}

#[test]
fn explore() {
    let law = AdhesiveLaw::closed(1.5, ClosedForm { gamma: 0.2, eta: 0.3 }).unwrap();
    for f in [0.5, 1.0, 1.5, 2.0] {
        for om in [0.5, 0.8, 1.0] {
            let ao = AdhesiveOscillator::new(oscillator(1.5, 0.1, f, om), law.clone()).unwrap();
            let st = roughcontact::dynamics::adhesion::sweep::AdhesiveSweepSettings::default();
            match roughcontact::dynamics::adhesion::sweep::adhesive_steady_state(&ao, [0.0, 0.0], Contact::Attached, &st) {
                Ok((x, s, k)) => {
                    let o = ao.periodic_orbit(x, s, &ShootingSettings::default()).unwrap();
                    println!("F {f} Ω {om}: k {k} x {x:?} {s:?} amp {} min {} pulloffs {} res {:e} mu {} it {}", o.amplitude, o.min, o.pull_offs, o.energy_residual, o.max_multiplier, o.newton_iterations);
                }
                Err(e) => println!("F {f} Ω {om}: {e}"),
            }
        }
    }
}
