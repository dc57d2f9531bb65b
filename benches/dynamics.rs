//! The arm's dynamics by route, measured to choose one (issue 12): M(q) and C qd + g on 20,000
//! seeded states of each shipped arm, by the n-joint Newton-Euler chain in Rust
//! (`multibody`), by MuJoCo's own stages (`Data::rigid_body`: kinematics, composite inertia,
//! RNE) and, on the Table I arm, by the closed forms of `arm`. Medians of several runs, one run.
//! `cargo bench --bench dynamics [-- RUNS]`.

use redundant_plan::arm::{Arm, Vec3};
use redundant_plan::mujoco::{Data, Model};
use redundant_plan::multibody::Chain;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

mod common;

use common::{median, runs};

const STATES: usize = 20_000;

/// Seeded states (q within +-2 rad, qd within +-3 rad/s), SplitMix64 as in the tests.
fn states(n: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut x: u64 = 12;
    let mut next = |r: f64| {
        x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        r * (2.0 * ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 - 1.0)
    };
    (0..STATES)
        .map(|_| {
            let q = (0..n).map(|_| next(2.0)).collect();
            let qd = (0..n).map(|_| next(3.0)).collect();
            (q, qd)
        })
        .collect()
}

/// Median microseconds per state of `f` over `runs` passes.
fn time_per_state(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64() * 1e6 / STATES as f64
        })
        .collect();
    median(&mut t)
}

fn main() {
    let runs = runs(5);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    println!("M(q) and C qd + g per state, us (median of {runs} passes of {STATES} states)");
    println!(
        "{:<12} {:>10} {:>10} {:>10}",
        "arm", "multibody", "mujoco", "closed"
    );
    for name in ["arm3.xml", "iiwa14.xml"] {
        let model = Model::from_xml(&root.join("models").join(name)).expect("model loads");
        let chain = Chain::from_model(&model).expect("a serial chain");
        let s = states(chain.dof());
        let rust = time_per_state(runs, || {
            for (q, qd) in &s {
                black_box((chain.mass_matrix(q), chain.bias(q, qd)));
            }
        });
        let mut data = Data::new(&model);
        let mj = time_per_state(runs, || {
            for (q, qd) in &s {
                data.qpos_mut().copy_from_slice(q);
                data.qvel_mut().copy_from_slice(qd);
                data.rigid_body();
                black_box((data.full_mass_matrix(), data.qfrc_bias()[0]));
            }
        });
        let closed = (name == "arm3.xml").then(|| {
            let arm = Arm::from_model(&model).expect("the Table I arm");
            time_per_state(runs, || {
                for (q, qd) in &s {
                    let (q, qd) = (Vec3::from_column_slice(q), Vec3::from_column_slice(qd));
                    black_box((arm.mass_matrix(&q), arm.coriolis(&q, &qd)));
                }
            })
        });
        let closed = closed.map_or("-".to_string(), |c| format!("{c:.3}"));
        println!("{name:<12} {rust:>10.3} {mj:>10.3} {closed:>10}");
    }
}
