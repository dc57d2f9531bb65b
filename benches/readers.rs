//! The CAD readers' cost against the drawing's size: a DXF square of 1k, 10k and 100k LINE
//! entities in a scrambled drawing order and directions (read and joined end to end), and a
//! G-code program of as many G1 lines. Medians over rounds, and the time per entity (flat
//! when the cost is linear). `cargo bench --bench readers [-- ROUNDS]`.

use redundant_plan::cad::{dxf, gcode};
use std::time::Instant;

mod common;

use common::{median, runs};

/// An ASCII DXF of `n` LINEs around a square, 1 mm each, entity i holding side k = i * 7919
/// mod n (a permutation when n is not a multiple of 7919), every other one drawn backwards.
fn square_dxf(n: usize) -> String {
    let corner = |k: usize| {
        let (q, t) = (n / 4, (k % (n / 4)) as f64);
        let s = q as f64;
        match (k / q) % 4 {
            0 => (t, 0.0),
            1 => (s, t),
            2 => (s - t, s),
            _ => (0.0, s - t),
        }
    };
    let mut out = String::from("0\nSECTION\n2\nENTITIES\n");
    for i in 0..n {
        let k = (i * 7919) % n;
        let (mut a, mut b) = (corner(k), corner((k + 1) % n));
        if i % 2 == 1 {
            std::mem::swap(&mut a, &mut b);
        }
        out += &format!(
            "0\nLINE\n5\n{:X}\n8\n0\n10\n{}\n20\n{}\n30\n0\n11\n{}\n21\n{}\n31\n0\n",
            i + 16,
            a.0,
            a.1,
            b.0,
            b.1
        );
    }
    out + "0\nENDSEC\n0\nEOF\n"
}

/// A G-code program of `n` G1 moves of 1 mm along x and back (a zigzag would turn: straight).
fn straight_gcode(n: usize) -> String {
    let mut out = String::from("G21 G90\nG0 X0 Y0\n");
    for i in 1..=n {
        out += &format!("G1 X{i}\n");
    }
    out
}

/// The median time of `f` over `rounds` runs, s.
fn timed(rounds: usize, f: &dyn Fn()) -> f64 {
    let mut per: Vec<f64> = (0..rounds)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64()
        })
        .collect();
    median(&mut per)
}

fn main() {
    let rounds = runs(5).max(1);
    println!("CAD readers, {rounds} rounds each (median)");
    for n in [1_000, 10_000, 100_000] {
        let text = square_dxf(n);
        let t = timed(rounds, &|| {
            let pieces = dxf::parse(text.as_bytes()).expect("the square reads");
            assert_eq!(pieces.len(), n);
        });
        let us = t * 1e6 / n as f64;
        println!("dxf   {n:>7} LINEs: {t:8.4} s, {us:.2} us per entity");
    }
    for n in [1_000, 10_000, 100_000] {
        let text = straight_gcode(n);
        let t = timed(rounds, &|| {
            let pieces = gcode::parse(&text).expect("the program reads");
            assert_eq!(pieces.len(), n);
        });
        let us = t * 1e6 / n as f64;
        println!("gcode {n:>7} lines: {t:8.4} s, {us:.2} us per line");
    }
}
