//! Output times of the integrator: stop times, which the steps land on exactly (e.g. Poincaré
//! sections at multiples of the forcing period), and sample times, filled from the dense
//! output of the accepted step that covers them. A cursor walks each increasing list once.

use super::stepper::Step;

/// Times within rounding of t: a stop or t_end this close to t has been reached.
pub(super) fn near(s: f64, t: f64) -> bool {
    s - t <= 4.0 * f64::EPSILON * t.abs().max(1.0)
}

/// The cursors into the stop and sample times and the states recorded at them.
pub(super) struct Output<'s> {
    stop_times: &'s [f64],
    sample_times: &'s [f64],
    next_stop: usize,
    next_sample: usize,
    pub stops: Vec<(f64, Vec<f64>)>,
    pub samples: Vec<(f64, Vec<f64>)>,
}

impl<'s> Output<'s> {
    /// Cursors at the start t0, with the samples at exactly t0 recorded (state y0).
    pub fn new(stop_times: &'s [f64], sample_times: &'s [f64], t0: f64, y0: &[f64]) -> Self {
        let mut next_sample = sample_times.iter().position(|&s| s >= t0).unwrap_or(sample_times.len());
        let mut samples = Vec::new();
        while next_sample < sample_times.len() && sample_times[next_sample] == t0 {
            samples.push((t0, y0.to_vec()));
            next_sample += 1;
        }
        let next_stop = stop_times.iter().position(|&s| s > t0).unwrap_or(stop_times.len());
        Output { stop_times, sample_times, next_stop, next_sample, stops: Vec::new(), samples }
    }

    /// Record the state y at every stop time within rounding of t (e.g. after a restart just
    /// before it, or at the end).
    pub fn reach_stops_near(&mut self, t: f64, y: &[f64]) {
        while self.next_stop < self.stop_times.len() && near(self.stop_times[self.next_stop], t) {
            self.stops.push((self.stop_times[self.next_stop], y.to_vec()));
            self.next_stop += 1;
        }
    }

    /// Where the next step must land: the next stop time, or t_end.
    pub fn target(&self, t_end: f64) -> f64 {
        match self.stop_times.get(self.next_stop) {
            Some(&s) => s.min(t_end),
            None => t_end,
        }
    }

    /// Fill the sample times up to t_stop from the accepted step `st`.
    pub fn fill_samples(&mut self, st: &Step, t_stop: f64) {
        while self.next_sample < self.sample_times.len() && self.sample_times[self.next_sample] <= t_stop {
            let ts = self.sample_times[self.next_sample];
            let mut ys = vec![0.0; st.y1.len()];
            if ts == st.t1() {
                ys.copy_from_slice(&st.y1)
            } else {
                st.dense(ts, &mut ys)
            };
            self.samples.push((ts, ys));
            self.next_sample += 1;
        }
    }

    /// After a step that landed on `target` at t with state y: record it if it is the next stop
    /// time, and pass the stop times it covers.
    pub fn landed_on(&mut self, target: f64, t: f64, y: &[f64]) {
        if self.stop_times.get(self.next_stop) == Some(&target) {
            self.stops.push((t, y.to_vec()));
            self.next_stop += 1;
            while self.next_stop < self.stop_times.len() && self.stop_times[self.next_stop] <= t {
                self.next_stop += 1;
            }
        }
    }
}
