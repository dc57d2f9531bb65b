//! Estimating joint speed and acceleration from quantised angles alone, causally, as the real
//! controller does: a third-order tracking observer per joint (position, speed, acceleration),
//! and the same idea in second order for the servo's own speed estimate.
//!
//! Tracking observer (bandwidth w, all three poles at -w), per step h with error e = q_meas - q^:
//! q^ += h (v^ + 3 w e), v^ += h (a^ + 3 w^2 e), a^ += h w^3 e.

/// Encoder: the angle rounded to whole counts (counts per revolution; 0 = exact).
pub fn quantise(q: f64, counts: u64) -> f64 {
    if counts == 0 {
        return q;
    }
    let step = 2.0 * std::f64::consts::PI / counts as f64;
    (q / step).round() * step
}

/// Third-order tracking observer of one joint: angle, speed and acceleration estimates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracker3 {
    /// Bandwidth, rad/s.
    pub w: f64,
    /// Angle estimate, rad.
    pub q: f64,
    /// Speed estimate, rad/s.
    pub v: f64,
    /// Acceleration estimate, rad/s^2.
    pub a: f64,
}

impl Tracker3 {
    /// At rest at angle q0.
    pub fn new(w: f64, q0: f64) -> Self {
        Tracker3 { w, q: q0, v: 0.0, a: 0.0 }
    }

    /// One step of length h (s) with the measured angle.
    pub fn update(&mut self, q_meas: f64, h: f64) {
        let e = q_meas - self.q;
        let w = self.w;
        // semi-implicit: the highest derivative first keeps the loop stable up to w h ~ 1
        self.a += h * w * w * w * e;
        self.v += h * (self.a + 3.0 * w * w * e);
        self.q += h * (self.v + 3.0 * w * e);
    }
}

/// Second-order tracking loop (a PLL-like speed estimator), both poles at -w.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracker2 {
    /// Bandwidth, rad/s.
    pub w: f64,
    /// Angle estimate, rad.
    pub q: f64,
    /// Speed estimate, rad/s.
    pub v: f64,
}

impl Tracker2 {
    /// At rest at angle q0.
    pub fn new(w: f64, q0: f64) -> Self {
        Tracker2 { w, q: q0, v: 0.0 }
    }

    /// One step of length h (s): v^ += h w^2 e, q^ += h (v^ + 2 w e).
    pub fn update(&mut self, q_meas: f64, h: f64) {
        let e = q_meas - self.q;
        self.v += h * self.w * self.w * e;
        self.q += h * (self.v + 2.0 * self.w * e);
    }
}
