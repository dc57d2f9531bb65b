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

/// Offline, zero-lag smoother for analysis (not causal): a centred quadratic least-squares fit
/// over 2W + 1 samples (Savitzky-Golay). For the window i = -W..W with m = W (W + 1) / 3:
/// qd = sum(i q_i) / (dt sum(i^2)), qdd = 2 sum((i^2 - m) q_i) / (dt^2 sum((i^2 - m)^2)).
/// Returns (qd, qdd) per sample; near the ends the window shrinks.
pub fn smooth(q: &[f64], dt: f64, half_window: usize) -> Vec<(f64, f64)> {
    let n = q.len();
    (0..n)
        .map(|k| {
            let w = half_window.min(k).min(n - 1 - k) as i64;
            if w == 0 {
                return (0.0, 0.0);
            }
            let m = (w * (w + 1)) as f64 / 3.0;
            let (mut b, mut sb, mut c, mut sc) = (0.0, 0.0, 0.0, 0.0);
            for i in -w..=w {
                let qi = q[(k as i64 + i) as usize];
                let (fi, gi) = (i as f64, (i * i) as f64 - m);
                b += fi * qi;
                sb += fi * fi;
                c += gi * qi;
                sc += gi * gi;
            }
            let qdd = if sc > 0.0 {
                2.0 * c / (sc * dt * dt)
            } else {
                0.0
            };
            (b / (sb * dt), qdd)
        })
        .collect()
}
