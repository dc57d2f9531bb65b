//! Estimating joint speed and acceleration from quantised angles alone, causally, as the real
//! controller does: a third-order tracking observer per joint (position, speed, acceleration),
//! and the same idea in second order for the servo's own speed estimate.
//!
//! Both are critically damped fading-memory (alpha-beta-gamma) filters: predict over the step h,
//! then correct with the innovation e = q_meas - q_pred. With theta = exp(-w h) (w the
//! bandwidth), third order: alpha = 1 - theta^3, beta = 1.5 (1 - theta)^2 (1 + theta),
//! gamma = 0.5 (1 - theta)^3; second order: alpha = 1 - theta^2, beta = (1 - theta)^2. They track a
//! polynomial of their order without lag.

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
        Tracker3 {
            w,
            q: q0,
            v: 0.0,
            a: 0.0,
        }
    }

    /// One step of length h (s) with the measured angle.
    pub fn update(&mut self, q_meas: f64, h: f64) {
        let th = (-self.w * h).exp();
        let (alpha, beta, gamma) = (
            1.0 - th.powi(3),
            1.5 * (1.0 - th).powi(2) * (1.0 + th),
            0.5 * (1.0 - th).powi(3),
        );
        // predict: q + h v + h^2 a / 2, v + h a
        let q_pred = self.q + h * self.v + 0.5 * h * h * self.a;
        let v_pred = self.v + h * self.a;
        let e = q_meas - q_pred;
        // correct
        self.q = q_pred + alpha * e;
        self.v = v_pred + beta / h * e;
        self.a += 2.0 * gamma / (h * h) * e;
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

    /// One step of length h (s) with the measured angle.
    pub fn update(&mut self, q_meas: f64, h: f64) {
        let th = (-self.w * h).exp();
        let (alpha, beta) = (1.0 - th * th, (1.0 - th).powi(2));
        let q_pred = self.q + h * self.v;
        let e = q_meas - q_pred;
        self.q = q_pred + alpha * e;
        self.v += beta / h * e;
    }
}
