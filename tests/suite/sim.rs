//! The simulation-in-the-loop harness: the planner's dynamics agree with MuJoCo along a real
//! plan, the torque gate passes the paper's plan and the optimal plan of every shipped path
//! (which does not chatter on the straight) and can fail, fig6 estimates follow their
//! references, the observer's accuracy on a known trajectory, determinism, and the CLI.

use crate::common;

use redundant_plan::arm::Arm;
use redundant_plan::mujoco::Model;
use redundant_plan::path::HandPath;
use redundant_plan::plan::Plan;
use redundant_plan::planner::PlannerConfig;
use redundant_plan::planner::{Quiet, SearchConfig};
use redundant_plan::report::simfiles::write_fig8;
use redundant_plan::report::simfiles::FIG8_FILES;
use redundant_plan::robot::table1::plan;
use redundant_plan::sim::arm::SimArm;
use redundant_plan::sim::config::HarnessConfig;
use redundant_plan::sim::observer::{quantise, Tracker3};
use redundant_plan::sim::scenario::{fig6, fig8, Fig6Config, Fig6Scenario};
use std::sync::OnceLock;

fn make(margin: f64) -> Plan {
    let (_, arm) = common::load();
    let path = HandPath::from_file(&common::root().join("paths/frame.json")).unwrap();
    let config = PlannerConfig {
        search: SearchConfig {
            margin,
            ..SearchConfig::default()
        },
        ..PlannerConfig::default()
    };
    let planned = plan(&arm, &path, &config, &Quiet).unwrap();
    planned
        .plan_file(&config, &common::model_path(), &path)
        .unwrap()
}

fn default_plan() -> &'static Plan {
    static P: OnceLock<Plan> = OnceLock::new();
    P.get_or_init(|| make(0.1))
}

fn model() -> (Model, Arm) {
    common::load()
}

#[test]
fn ideal_servo_reproduces_the_planned_torque() {
    // no current lag, no quantisation, feed-forward on: what remains is MuJoCo against the
    // planner's dynamics on the real trajectory, plus the velocity loop's small corrections
    let (m, arm) = model();
    let p = default_plan();
    let (out, _) = fig8(&m, &SimArm::planar(&arm), p, &HarnessConfig::ideal()).unwrap();
    let rel: Vec<f64> = (0..3)
        .map(|j| {
            let (mut e2, mut r2) = (0.0, 0.0);
            for k in 0..p.len() {
                e2 += (out.record.tau[k][j] - p.tau[k][j]).powi(2);
                r2 += p.tau[k][j].powi(2);
            }
            (e2 / r2).sqrt()
        })
        .collect();
    // RMS torque error / RMS torque, measured 3.5 % / 0.68 % / 0.064 % on the 0.2444 m/s plan
    let bound = [0.05, 0.015, 0.002];
    assert!(
        (0..3).all(|j| rel[j] < bound[j]),
        "RMS torque error / RMS torque per joint {rel:?}, bounds {bound:?}"
    );
}

#[test]
fn the_gate_passes_the_default_plan_and_trips_on_margin_zero_or_a_slow_current_loop() {
    let (m, arm) = model();
    let (_, ok) = fig8(
        &m,
        &SimArm::planar(&arm),
        default_plan(),
        &HarnessConfig::default(),
    )
    .unwrap();
    assert!(
        ok.pass,
        "default plan at the default margin must pass: {:?}",
        ok.joints
    );
    let (out, _) = fig8(
        &m,
        &SimArm::planar(&arm),
        default_plan(),
        &HarnessConfig::default(),
    )
    .unwrap();
    for (j, s) in ok.joints.iter().enumerate() {
        // the summary's peaks are the record's: the largest per-tick peak over the run
        let peak = out.record.tau_peak.iter().map(|t| t[j]).fold(0.0, f64::max);
        assert!(
            (s.peak_torque_ratio - peak / arm.torque_limit[j]).abs() < 1e-12,
            "joint {}: summary {} vs record {}",
            j + 1,
            s.peak_torque_ratio,
            peak / arm.torque_limit[j]
        );
        let planned = arm.torque_limit[j] * (1.0 - default_plan().torque_margin);
        assert!((s.overshoot_above_planned - (peak / planned - 1.0)).abs() < 1e-12);
    }
    let (_, zero) = fig8(
        &m,
        &SimArm::planar(&arm),
        &make(0.0),
        &HarnessConfig::default(),
    )
    .unwrap();
    assert!(
        !zero.pass,
        "a margin-0 plan at its top speed must trip the gate: {:?}",
        zero.joints
    );
    let slow = HarnessConfig {
        current_lag: 5e-3,
        ..HarnessConfig::default()
    };
    let (lag_out, lag) = fig8(&m, &SimArm::planar(&arm), default_plan(), &slow).unwrap();
    assert!(
        !lag.pass,
        "a 5 ms current loop must trip the gate: {:?}",
        lag.joints
    );
    // the failure named is in the record: joint j's largest per-tick peak, at that tick
    let redundant_plan::sim::scenario::OverLimit {
        joint: j,
        time_s: t,
        torque_nm: tau,
    } = lag.failure.unwrap();
    let (k, peak) = lag_out
        .record
        .tau_peak
        .iter()
        .map(|p| p[j - 1])
        .enumerate()
        .fold((0, 0.0), |a, (k, p)| if p > a.1 { (k, p) } else { a });
    assert!((tau - peak).abs() < 1e-12 && (t - lag_out.record.t[k]).abs() < 1e-9);
    // and no joint before j exceeded its limit
    assert!((0..j - 1).all(|i| lag.joints[i].peak_torque_ratio <= 1.0));
}

#[test]
fn fig6_estimates_follow_the_references() {
    let (m, _) = model();
    let (reference, _, est, s) = fig6(
        &m,
        &Fig6Scenario::Planar(Fig6Config::default()),
        &HarnessConfig::default(),
    )
    .unwrap();
    // Rx is read from the angles directly (quantisation 4.8e-5 rad against a 0.15 rad swing);
    // Rv through the observer's speed (lag about 3 / 300 s on 0.1 s ramps);
    // Ra through its acceleration: the bang-bang steps take about 10 ms to follow and the
    // estimate vibrates, as in the paper's Fig. 6: measured 0.17 of the 40 rad/s^2 range
    assert!(s.rx_rms_rel < 0.01, "{s:?}");
    assert!(s.rv_rms_rel < 0.02, "{s:?}");
    assert!(s.ra_rms_rel < 0.3, "{s:?}");
    // and the estimate does see the switching: its mean over each bang has the right sign
    let mean = |a: usize, b: usize| est[a..b].iter().map(|e| e[2]).sum::<f64>() / (b - a) as f64;
    assert!(
        mean(130, 200) > 15.0 && mean(230, 400) < -15.0,
        "Ra estimate must follow +A, -A"
    );
    assert_eq!(reference.ra.len(), est.len());
}

#[test]
fn observer_recovers_speed_and_acceleration_of_a_known_trajectory() {
    // q = A sin(w t), sampled every 1 ms, quantised to 2^17 counts per revolution
    let (amp, w, h) = (1.0, 2.0 * std::f64::consts::PI * 2.0, 1e-3);
    let mut o = Tracker3::new(300.0, 0.0);
    o.v = amp * w; // start on the trajectory (its speed at t = 0)
    let (mut ev, mut ea) = (0.0f64, 0.0f64);
    for k in 1..3000 {
        let t = k as f64 * h;
        o.update(quantise(amp * (w * t).sin(), 1 << 17), h);
        if t > 0.1 {
            ev = ev.max((o.v - amp * w * (w * t).cos()).abs());
            ea = ea.max((o.a + amp * w * w * (w * t).sin()).abs());
        }
    }
    // bounds: speed within 0.5 % of its amplitude (12.6 rad/s). The acceleration estimate lags
    // by about 2/w_obs (7 ms at 300 rad/s) behind a trajectory whose jerk is A w^3 = 2000
    // rad/s^3, so its error is bounded by A w^3 * 2 / w_obs = 13 rad/s (8 % of its 158 rad/s^2
    // amplitude) plus quantisation noise: measured 19.5, bound 25
    assert!(ev < 0.005 * amp * w, "speed error {ev}");
    assert!(ea < 25.0, "acceleration error {ea}");
}

#[test]
fn same_plan_and_config_give_byte_identical_files() {
    let (m, arm) = model();
    let p = default_plan();
    let dirs: Vec<_> = (0..2)
        .map(|i| std::env::temp_dir().join(format!("rp-sim-det-{}-{i}", std::process::id())))
        .collect();
    for d in &dirs {
        std::fs::create_dir_all(d).unwrap();
        let (out, s) = fig8(&m, &SimArm::planar(&arm), p, &HarnessConfig::default()).unwrap();
        write_fig8(d, (&SimArm::planar(&arm), p), &out, &s, (&[], &[])).unwrap();
    }
    for f in FIG8_FILES {
        let a = std::fs::read(dirs[0].join(f)).unwrap();
        let b = std::fs::read(dirs[1].join(f)).unwrap();
        assert!(a == b, "{f} differs between two runs");
    }
    let header = std::fs::read_to_string(dirs[0].join("fig8.csv")).unwrap();
    assert!(header.starts_with(
        "t_s,phase,q1_ref_rad,q1_rad,qd1_ref_rad_s,qd1_est_rad_s,tau1_plan_Nm,tau1_Nm,"
    ));
}

fn sim(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_sim"))
        .args(args)
        .current_dir(common::root())
        .output()
        .unwrap()
}

#[test]
fn sim_cli_gate_and_bad_input() {
    let dir = std::env::temp_dir().join(format!("rp-sim-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.json");
    default_plan().write(&good).unwrap();
    let out_dir = dir.join("run");
    let ok = sim(&[good.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(String::from_utf8_lossy(&ok.stdout).contains("PASS"));
    for f in FIG8_FILES {
        assert!(out_dir.join(f).exists(), "{f}");
    }
    // the gate: a slow current loop trips it with exit 1 and one line naming joint, time, value
    let slow = dir.join("slow.toml");
    std::fs::write(&slow, "current_lag = 0.005\n").unwrap();
    let fail = sim(&[
        good.to_str().unwrap(),
        "--config",
        slow.to_str().unwrap(),
        "--out",
        dir.join("slow").to_str().unwrap(),
    ]);
    assert_eq!(fail.status.code(), Some(1));
    let err = String::from_utf8_lossy(&fail.stderr);
    assert!(
        err.contains("FAIL: joint") && err.contains("exceeds tau_lim") && err.contains("at t ="),
        "{err}"
    );
    // bad input: exit 2 and nothing written
    let mut wrong_model = default_plan().clone();
    wrong_model.model.sha256 = "0".repeat(64);
    let mut short = default_plan().clone();
    short.rx.pop();
    let cases = [
        (wrong_model, "made for another model"),
        (short, "plan rx: has"),
    ];
    for (i, (p, want)) in cases.into_iter().enumerate() {
        let file = dir.join(format!("bad{i}.json"));
        p.write(&file).unwrap();
        let target = dir.join(format!("bad{i}"));
        let r = sim(&[file.to_str().unwrap(), "--out", target.to_str().unwrap()]);
        assert_eq!(r.status.code(), Some(2));
        assert!(
            String::from_utf8_lossy(&r.stderr).contains(want),
            "{}",
            String::from_utf8_lossy(&r.stderr)
        );
        assert!(!target.exists() && !target.with_extension("partial").exists());
    }
    // NaN cannot even be written as JSON; a file with a null in place of a number is refused
    let text = std::fs::read_to_string(&good)
        .unwrap()
        .replacen("\"qd\":[[", "\"qd\":[[null,", 1);
    let file = dir.join("null.json");
    std::fs::write(&file, text).unwrap();
    let target = dir.join("null");
    let r = sim(&[file.to_str().unwrap(), "--out", target.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.starts_with("error: ") && err.contains("null"), "{err}");
    assert!(!target.exists() && !target.with_extension("partial").exists());
    // an --out folder holding anything sim does not write is refused and left as it was
    let foreign = dir.join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("plan.json"), "{}").unwrap();
    let r = sim(&[good.to_str().unwrap(), "--out", foreign.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("refusing to replace"));
    assert!(foreign.join("plan.json").exists() && !foreign.join("fig8.csv").exists());
    // while a folder a run wrote is replaced by the next run
    let again = sim(&[good.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    let bad_config = dir.join("bad.toml");
    std::fs::write(&bad_config, "curent_lag = 1\n").unwrap();
    let r = sim(&[
        good.to_str().unwrap(),
        "--config",
        bad_config.to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        err.contains("unknown field") && err.lines().count() == 1,
        "{err}"
    );
    // settings out of range: an infinite bandwidth, a negative lag
    for (text, want) in [
        (
            "observer_bandwidth = inf\n",
            "observer_bandwidth = inf: must be positive and finite",
        ),
        (
            "current_lag = -1e-3\n",
            "current_lag = -0.001: must be finite and >= 0",
        ),
    ] {
        std::fs::write(&bad_config, text).unwrap();
        let r = sim(&[
            good.to_str().unwrap(),
            "--config",
            bad_config.to_str().unwrap(),
        ]);
        assert_eq!(r.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&r.stderr).contains(want), "{text}");
    }
}

#[test]
fn offline_smoother_is_exact_on_quadratics_and_has_no_lag() {
    use redundant_plan::sim::observer::smooth;
    let dt = 1e-3;
    let q: Vec<f64> = (0..200)
        .map(|k| {
            let t = k as f64 * dt;
            0.3 + 2.0 * t - 7.0 * t * t
        })
        .collect();
    for (k, (v, a)) in smooth(&q, dt, 6).iter().enumerate().skip(6).take(180) {
        let t = k as f64 * dt;
        assert!(
            (v - (2.0 - 14.0 * t)).abs() < 1e-9 && (a + 14.0).abs() < 1e-6,
            "k {k}: {v} {a}"
        );
    }
}

#[test]
fn the_default_plan_of_every_shipped_table1_path_passes_the_gate_and_holds_ra_on_the_straight() {
    // measured (peak |tau|/tau_lim; the largest torque change between two samples away from
    // the hand's acceleration jumps): frame 0.2831 m/s, 0.966, 1.51; frame3 0.2365 m/s, 0.980,
    // 1.35; freeform 0.2726 m/s, 0.979, 1.35. The 10 % margin covers what the servo adds. The
    // changes away from jumps are switches of Ra between its extremes near the corners, where
    // the sets are thin; on the straight stretches the motion holds Ra: the beam's roomiest
    // motion alone changed the torque by over 0.2 tau_lim at 79 samples on the frame, this one
    // at 58 (none of them on the first 40 mm of the path)
    let (m, arm) = model();
    for name in ["frame", "frame3", "freeform"] {
        let p = common::shipped_optimal_plan(name);
        let (_, s) = fig8(&m, &SimArm::planar(&arm), &p, &HarnessConfig::default()).unwrap();
        assert!(
            s.pass,
            "{name}: optimal plan at {} m/s: {:?}",
            p.hand_speed, s.joints
        );
        // the first straight stretch (every shipped path starts with a line of 30 mm or more):
        // the torque changes smoothly (measured at most 0.164 tau_lim, 0.44 for the roomiest
        // motion alone)
        let straight = (1..p.len())
            .filter(|&k| p.s[k] > 0.002 && p.s[k] < 0.025)
            .map(|k| torque_change(&p, k, &arm.torque_limit))
            .fold(0.0f64, f64::max);
        assert!(straight < 0.2, "{name}: {straight}");
        // the check reports the largest change away from the jumps, the stretch's among them
        let steps = common::check(&p).unwrap().torque_steps.unwrap();
        let away = steps.away.unwrap();
        assert!(away.ratio >= straight, "{name}: {steps:?}");
        // and it lies two samples or more from every jump of the hand's acceleration: the
        // path's curvature jumps and ends, where the hand starts and stops moving
        let path = HandPath::from_spec(p.path.clone()).unwrap();
        let k = (1..p.len()).find(|&k| p.s[k] == away.s && p.s[k] != p.s[k - 1]);
        let k = k.expect("the largest change is where the hand moves");
        let moving = |k: usize| p.s[k] != p.s[k - 1];
        // the first interval that moves and the first at rest after the last that moves
        let start = (1..p.len()).find(|&k| moving(k)).unwrap();
        let stop = (1..p.len()).rev().find(|&k| moving(k)).unwrap() + 1;
        let mut edges = vec![start, stop];
        for j in path.curvature_jumps().into_iter().chain([0.0, path.length]) {
            // the first sample at or beyond the jump
            edges.extend((1..p.len()).find(|&i| p.s[i] >= j && p.s[i - 1] <= j));
        }
        assert!(
            edges.iter().all(|&e| k.abs_diff(e) >= 2),
            "{name}: {away:?} (sample {k}) next to a jump at {edges:?}"
        );
    }
}

/// max_i |tau_k,i - tau_k-1,i| / tau_lim_i.
fn torque_change(p: &Plan, k: usize, limit: &[f64]) -> f64 {
    (0..limit.len())
        .map(|i| (p.tau[k][i] - p.tau[k - 1][i]).abs() / limit[i])
        .fold(0.0, f64::max)
}

#[test]
fn a_reference_of_unequal_lengths_is_an_error_not_a_panic() {
    use redundant_plan::sim::harness::{run, Reference};
    let (m, arm) = model();
    let mut reference = Reference::from_plan(default_plan());
    reference.tau.pop();
    let err = run(
        &m,
        &SimArm::planar(&arm),
        &HarnessConfig::default(),
        &reference,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("reference tau: expected"), "{err}");
    let empty = Reference {
        q: Vec::new(),
        ..reference
    };
    assert!(run(&m, &SimArm::planar(&arm), &HarnessConfig::default(), &empty).is_err());
}

#[test]
fn fig6_gates_on_the_torque_limits_too() {
    let (m, arm) = model();
    let (_, out, _, calm) = fig6(
        &m,
        &Fig6Scenario::Planar(Fig6Config::default()),
        &HarnessConfig::default(),
    )
    .unwrap();
    // measured 0.21 / 0.58 / 0.79 of tau_lim at the default 20 rad/s^2
    assert!(calm.pass && calm.failure.is_none(), "{calm:?}");
    let peak = |j: usize| out.peak_torque[j] / arm.torque_limit[j];
    assert!((0..3).all(|j| (calm.peak_torque_ratio[j] - peak(j)).abs() < 1e-12));
    // four times the bang-bang amplitude asks more torque than the motors may give
    let hard = Fig6Config {
        amplitude: 80.0,
        ..Fig6Config::default()
    };
    let (_, out, _, s) = fig6(&m, &Fig6Scenario::Planar(hard), &HarnessConfig::default()).unwrap();
    assert!(!s.pass, "{s:?}");
    let redundant_plan::sim::scenario::OverLimit {
        joint: j,
        time_s: t,
        torque_nm: tau,
    } = s.failure.unwrap();
    assert!(tau > arm.torque_limit[j - 1] && (tau - out.peak_torque[j - 1]).abs() < 1e-12);
    assert!((t - out.peak_time[j - 1]).abs() < 1e-12);
}

#[test]
fn servo_gains_of_the_wrong_count_are_refused_before_anything_is_planned_or_written() {
    let dir = std::env::temp_dir().join(format!("rp-gains-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("bad.toml"), "velocity_kp = [1.0, 0.3]\n").unwrap();
    let model = common::model_path();
    let args = ["--config", "bad.toml", "--model", model.to_str().unwrap()];
    let r = common::run_bin("sim", &args, &dir);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(
        r.stderr.contains("bad.toml") && r.stderr.contains("velocity_kp: expected 3 values, got 2"),
        "{}",
        r.stderr
    );
    assert!(!dir.join("results").exists(), "nothing planned or written");
    std::fs::remove_dir_all(&dir).unwrap();
}
