//! The check's rules over one interval k -> k+1: q integrating qd, qd integrating qdd, the hand
//! speed along a ramp, and the torques at the interval's end with Ra held and on both sides of
//! every curvature jump inside it. The redundant acceleration there is re-solved from MuJoCo's
//! task Jacobian: [J; U^T] qdd = [rdd - Jdot qd; Ra] (the paper's (5) differentiated, with
//! Ra = U^T qdd), Jdot qd by a central difference of J along qd.

use super::{fail, tol, within, Checker};
use crate::error::Result;
use crate::path::HandPath;
use crate::plan::{Phase, Plan};
use nalgebra::{DMatrix, DVector, Vector2, Vector3};

/// Arcs passed in fewer samples than this are too short for finite differences at dt.
pub const SHORT_ARC_SAMPLES: f64 = 8.0;

/// A point inside an interval where the torque is judged: q (rad), qd (rad/s), qdd (rad/s^2),
/// each n, and its fraction of the interval.
type Point = (DVector<f64>, DVector<f64>, DVector<f64>, f64);

/// When interval k lies on an arc the samples cannot resolve (passed in fewer than
/// [`SHORT_ARC_SAMPLES`] samples at the plan's speed), a hint naming it; empty otherwise.
fn short_arc_hint(path: &HandPath, plan: &Plan, k: usize) -> String {
    let (a, b) = (plan.s[k], plan.s[(k + 1).min(plan.len() - 1)]);
    path.segments
        .iter()
        .filter(|g| g.curvature != 0.0 && g.s0 < b && g.s0 + g.length > a)
        .map(|g| (g, g.length / (plan.hand_speed * plan.dt)))
        .find(|(_, samples)| *samples < SHORT_ARC_SAMPLES)
        .map_or(String::new(), |(g, samples)| {
            format!(
                "; the hand is on an arc of radius {:.2} mm passed in {samples:.1} samples at \
                 {:.4} m/s: too short to be followed at {} ms samples, give it a larger radius",
                1e3 / g.curvature.abs(),
                plan.hand_speed,
                plan.dt * 1e3
            )
        })
}

/// Row k of a plan's per-joint array as a vector (n).
fn row(a: &[Vec<f64>], k: usize) -> DVector<f64> {
    DVector::from_column_slice(&a[k])
}

/// Interval k's ends: q_k, q_k+1 (rad), qd_k, qd_k+1 (rad/s), each n.
fn ends(plan: &Plan, k: usize) -> [DVector<f64>; 4] {
    [
        row(&plan.q, k),
        row(&plan.q, k + 1),
        row(&plan.qd, k),
        row(&plan.qd, k + 1),
    ]
}

/// The tangent's turn between samples (omega dt, rad) up to which the trapezoid rule's error
/// on a turn is granted ([`Checker::turning_error`]): its first term A (omega dt)^2 / 12 is
/// within 2 % of the whole series there; beyond it the samples do not resolve the turn and no allowance is made.
pub const RESOLVED_TURN: f64 = 1.0;

/// The hand's acceleration along the ramp over interval k, m/s^2 (+a_in on the ramp-in and
/// into the path, -a_out out of it); `None` while the arm holds at rest.
fn ramp_sdd(plan: &Plan, k: usize) -> Option<f64> {
    if super::at_rest(plan, k) && super::at_rest(plan, k + 1) {
        return None;
    }
    match (plan.phase[k], plan.phase[k + 1]) {
        (_, Phase::RampIn) | (Phase::RampIn, _) => Some(plan.ramp_acceleration[0]),
        (_, Phase::RampOut) => Some(-plan.ramp_acceleration[1]),
        _ => None,
    }
}

impl Checker<'_, '_> {
    /// Interval k: the trapezoid rule on q (to [`tol::Q_FD`], [`tol::Q_FD_JUMP`] across a
    /// curvature jump, plus the rule's own error on a turn), then the ramp's or the path's rules.
    pub(super) fn interval(&mut self, k: usize) -> Result<()> {
        let plan = self.plan;
        let [q0, q1, v0, v1] = ends(plan, k);
        let jumps: Vec<f64> = (self.jumps.iter().copied())
            .filter(|&sj| sj > plan.s[k] && sj < plan.s[k + 1])
            .collect();
        // |(q1 - q0) / dt - (qd0 + qd1) / 2|
        let e = ((&q1 - &q0) / plan.dt - 0.5 * (&v0 + &v1)).amax();
        let limit = if jumps.is_empty() {
            self.r.q_fd_error = self.r.q_fd_error.max(e);
            tol::Q_FD + self.turning_error(k) * v0.amax().max(v1.amax())
        } else {
            self.r.q_fd_error_at_jumps = self.r.q_fd_error_at_jumps.max(e);
            tol::Q_FD_JUMP
        };
        if !within(e, limit) {
            let hint = short_arc_hint(&self.path, plan, k);
            let detail = format!("trapezoid residual {e:.3e} rad/s{hint}");
            return Err(fail("q does not integrate qd", plan, k, detail));
        }
        if plan.phase[k] == Phase::Path && plan.phase[k + 1] == Phase::Path {
            self.path_interval(k, &jumps)
        } else {
            self.ramp_interval(k)
        }
    }

    /// The trapezoid rule's own error over interval k on a turn, relative to the rate's
    /// amplitude: the joints' rates turn with the hand's tangent at omega = v kappa (kappa the
    /// larger |curvature| at the interval's ends), and for a rate A sin(omega t) the rule's error
    /// is A (omega dt)^2 / 12. 2.3e-3 on a 2 mm arc at 0.33 m/s and 1 ms; 9e-5 on the iiwa's
    /// 10 mm corners. None where omega dt exceeds [`RESOLVED_TURN`].
    fn turning_error(&self, k: usize) -> f64 {
        let plan = self.plan;
        let kappa = [plan.s[k], plan.s[k + 1]]
            .map(|s| self.path.point(s).curvature.abs())
            .into_iter()
            .fold(0.0, f64::max);
        // omega dt = v kappa dt
        let turn = plan.hand_speed * kappa * plan.dt;
        if turn > RESOLVED_TURN {
            return 0.0;
        }
        // (omega dt)^2 / 12
        turn * turn / 12.0
    }

    /// A ramp interval: qdd against qd (first order: no end-of-interval acceleration to average
    /// with), the hand speed against the recorded trapezoid, the torque at its end with Ra held
    /// under the ramp's hand acceleration (straight extensions: rdd = f' sdd).
    fn ramp_interval(&mut self, k: usize) -> Result<()> {
        let (plan, dt) = (self.plan, self.plan.dt);
        let (q1, v0, v1) = (row(&plan.q, k + 1), row(&plan.qd, k), row(&plan.qd, k + 1));
        // |(qd_k+1 - qd_k) / dt - qdd_k| / max |qdd|
        let e = ((&v1 - &v0) / dt - row(&plan.qdd, k)).amax() / self.qdd_max;
        self.r.ramp_qd_fd_error = self.r.ramp_qd_fd_error.max(e);
        if !within(e, tol::RAMP_QD_FD) {
            let detail = format!("relative residual {e:.3e}");
            return Err(fail("qd does not integrate qdd on a ramp", plan, k, detail));
        }
        let Some(sdd) = ramp_sdd(plan, k) else {
            return Ok(());
        };
        // the hand speed |Jp qd| changes by sdd dt over a ramp interval
        let speed = |c: &mut Self, i: usize| {
            c.place(&plan.q[i]);
            c.hand_speed(&plan.qd[i])
        };
        let (s0, s1) = (speed(self, k), speed(self, k + 1));
        if !within(s1 - s0 - sdd * dt, 1e-9) {
            let detail = format!(
                "{s0:.6} -> {s1:.6} m/s in one sample, the recorded ramp acceleration {sdd} m/s^2"
            );
            return Err(fail("hand speed off the ramp's trapezoid", plan, k, detail));
        }
        // rdd = f'(s) sdd at the interval's end
        let rdd = self.path.point_left(plan.s[k + 1]).f1 * sdd;
        let qdd_end = self.redundant_qdd(k + 1, (&q1, &v1), &rdd, plan.ra[k])?;
        self.interval_torques(k, &[(q1, v1, qdd_end, 1.0)])
    }

    /// A path interval: qd against the mean qdd over it (piecewise where the curvature jumps
    /// inside it; to [`tol::QD_FD`] plus the rule's error on a turn), the torque at its end with
    /// Ra held and on both sides of every jump.
    fn path_interval(&mut self, k: usize, jumps: &[f64]) -> Result<()> {
        let (plan, dt) = (self.plan, self.plan.dt);
        let [q0, q1, v0, v1] = ends(plan, k);
        let (sd, ra, qdd_k) = (plan.hand_speed, plan.ra[k], row(&plan.qdd, k));
        // on the path rdd = f''(s) sd^2
        let end_rdd = self.path.point_left(plan.s[k + 1]).f2 * sd * sd;
        let qdd_end = self.redundant_qdd(k + 1, (&q1, &v1), &end_rdd, ra)?;
        let (mut mean, mut phi0, mut qdd0) = (DVector::zeros(q0.len()), 0.0, qdd_k.clone());
        let mut points = Vec::new();
        for &sj in jumps {
            // the jump's fraction of the interval: phi = (s_j - s_k) / (s_k+1 - s_k)
            let phi = (sj - plan.s[k]) / (plan.s[k + 1] - plan.s[k]);
            // the state at the jump by Taylor expansion from the interval's start (qdd_k holds):
            // q = q_k + h qd_k + h^2 qdd_k / 2, qd = qd_k + h qdd_k, h = phi dt
            let h = phi * dt;
            let q = &q0 + h * &v0 + 0.5 * h * h * &qdd_k;
            let qd = &v0 + h * &qdd_k;
            let before =
                self.redundant_qdd(k, (&q, &qd), &(self.path.point_left(sj).f2 * sd * sd), ra)?;
            let after =
                self.redundant_qdd(k, (&q, &qd), &(self.path.point(sj).f2 * sd * sd), ra)?;
            // the mean of qdd over [phi0, phi] by the trapezoid rule
            mean += (phi - phi0) * 0.5 * (&qdd0 + &before);
            (phi0, qdd0) = (phi, after.clone());
            points.push((q.clone(), qd.clone(), before, phi));
            points.push((q, qd, after, phi));
        }
        mean += (1.0 - phi0) * 0.5 * (&qdd0 + &qdd_end);
        points.push((q1, v1.clone(), qdd_end, 1.0));
        // |(qd_k+1 - qd_k) / dt - mean qdd| / max |qdd|
        let e = ((&v1 - &v0) / dt - mean).amax() / self.qdd_max;
        self.r.qd_fd_error = self.r.qd_fd_error.max(e);
        if !within(e, tol::QD_FD + self.turning_error(k)) {
            let hint = short_arc_hint(&self.path, plan, k);
            let detail = format!("relative residual {e:.3e}{hint}");
            return Err(fail("qd does not integrate qdd", plan, k, detail));
        }
        self.interval_torques(k, &points)
    }

    /// The torques (MuJoCo's inverse dynamics plus the friction) at the given points inside
    /// interval k against the limits; a joint slower than [`tol::REVERSAL_SPEED`] inside the
    /// interval with either sign of its Coulomb friction.
    fn interval_torques(&mut self, k: usize, points: &[Point]) -> Result<()> {
        for (q, qd, qdd, phi) in points {
            let tau = self.torque(q.as_slice(), qd.as_slice(), qdd.as_slice())?;
            for (i, tau) in tau.into_iter().enumerate() {
                let c = self.joints.coulomb[i];
                // max over both signs of |x + c sign| = |x| + c, x the torque without Coulomb
                let worst = if *phi < 1.0 && qd[i].abs() < tol::REVERSAL_SPEED {
                    (tau - c * crate::arm::sign(qd[i])).abs() + c
                } else {
                    tau.abs()
                };
                let lim = self.joints.tau_lim[i];
                let ratio = &mut self.r.interval_torque_ratio[i];
                *ratio = ratio.max(worst / lim);
                if worst > lim * (1.0 + tol::INTERVAL) {
                    let detail = format!(
                        "joint {} at {phi:.2} of the interval: |tau| = {worst:.6} > {lim:.6} N m",
                        i + 1
                    );
                    return Err(fail(
                        "torque limit inside the interval",
                        self.plan,
                        k,
                        detail,
                    ));
                }
            }
        }
        Ok(())
    }

    /// MuJoCo's forward kinematics at q (n, rad): what the site's pose and Jacobian read.
    fn place(&mut self, q: &[f64]) {
        self.data.qpos_mut().copy_from_slice(q);
        self.data.rigid_body();
    }

    /// The task Jacobian J (m x n; m/rad and rad/rad) at the configuration last placed: the
    /// task's rows of the site's stacked [Jp; Jr].
    pub(super) fn task_jacobian(&self) -> DMatrix<f64> {
        let (jp, jr) = self.data.site_jacobian(self.site).unwrap_or_default();
        let col = |m: &DMatrix<f64>, c: usize| Vector3::new(m[(0, c)], m[(1, c)], m[(2, c)]);
        let cols: Vec<[f64; 6]> = (0..jp.ncols())
            .map(|c| self.task.pick(&col(&jp, c), &col(&jr, c)))
            .collect();
        DMatrix::from_fn(self.task.rows(), cols.len(), |r, c| cols[c][r])
    }

    /// U (n) of the task Jacobian `j` (m x n, m = n - 1): the generalised cross product of its
    /// rows (entry i: (-1)^i det(J without column i)), normalised, Sigma . U > 0 (sample k
    /// names a failure).
    pub(super) fn null_vector(&self, j: &DMatrix<f64>, k: usize) -> Result<DVector<f64>> {
        let n = j.ncols();
        // c_i = (-1)^i det(J without column i)
        let c = DVector::from_fn(n, |i, _| {
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            sign * j.clone().remove_column(i).determinant()
        });
        let norm = c.norm();
        if norm.is_nan() || norm <= 1e-12 {
            let detail = format!(
                "the task Jacobian's rows span {} of {}",
                j.rank(1e-9),
                j.nrows()
            );
            return Err(fail("singular configuration", self.plan, k, detail));
        }
        let u = c / norm;
        let sigma = DVector::from_column_slice(&self.plan.sigma);
        Ok(if sigma.dot(&u) < 0.0 { -u } else { u })
    }

    /// qdd (n, rad/s^2) at (q rad, qd rad/s) under the hand acceleration `rdd` (2, in the path
    /// plane, m/s^2; the held orientation's own acceleration 0) with Ra = `ra` (rad/s^2):
    /// [J; U^T] qdd = [rdd - Jdot qd; Ra] (sample k names a failure).
    fn redundant_qdd(
        &mut self,
        k: usize,
        (q, qd): (&DVector<f64>, &DVector<f64>),
        rdd: &Vector2<f64>,
        ra: f64,
    ) -> Result<DVector<f64>> {
        let jdot_qd = self.jdot_qd(q, qd)?;
        self.place(q.as_slice());
        let j = self.task_jacobian();
        let u = self.null_vector(&j, k)?;
        let m = j.nrows();
        let target = self
            .task
            .pick(&self.frame.direction(rdd), &Vector3::zeros());
        // A = [J; U^T] ((m + 1) x n, n = m + 1), b = [rdd - Jdot qd; Ra]
        let a = DMatrix::from_fn(m + 1, m + 1, |r, c| if r < m { j[(r, c)] } else { u[c] });
        let b = DVector::from_fn(
            m + 1,
            |r, _| if r < m { target[r] - jdot_qd[r] } else { ra },
        );
        a.lu().solve(&b).ok_or_else(|| {
            let detail = "[J; U^T] not invertible".into();
            fail("singular configuration", self.plan, k, detail)
        })
    }

    /// Jdot qd (m) at (q rad, qd rad/s): (J(q + h qd) - J(q - h qd)) qd / (2 h), the step
    /// h |qd|_inf = 1e-6 rad (truncation O(h^2), rounding 1e-10 relative).
    fn jdot_qd(&mut self, q: &DVector<f64>, qd: &DVector<f64>) -> Result<DVector<f64>> {
        let speed = qd.amax();
        if speed == 0.0 {
            return Ok(DVector::zeros(self.task.rows()));
        }
        let h = 1e-6 / speed;
        self.place((q + h * qd).as_slice());
        let ahead = self.task_jacobian();
        self.place((q - h * qd).as_slice());
        let behind = self.task_jacobian();
        // Jdot qd = (J(q + h qd) - J(q - h qd)) qd / (2 h)
        Ok((ahead - behind) * qd / (2.0 * h))
    }
}
