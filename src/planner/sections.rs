//! Partitioning the path into easy and difficult sections (Section IV-A): a difficult section
//! covers each arc plus a lead before and after it; easy sections are the rest. No overlap, no
//! gap; sections are ordered along s and cover [0, L].

use crate::path::HandPath;
use crate::plan::{Section, SectionKind};

/// Easy sections shorter than this (m) are merged into the difficult sections around them.
pub const MIN_EASY: f64 = 1e-3;

/// Difficult sections around every arc, widened by `lead` (m) on both sides and merged where
/// they meet; easy sections fill the gaps.
pub fn partition(path: &HandPath, lead: f64) -> Vec<Section> {
    let hard = path
        .segments
        .iter()
        .filter(|seg| seg.curvature != 0.0)
        .map(|seg| (seg.s0 - lead, seg.s0 + seg.length + lead));
    from_difficult(hard, path.length, MIN_EASY)
}

/// Sections from difficult intervals (m, in increasing order of start): each clipped to
/// [0, L], merged where less than `min_easy` (m, at least [`MIN_EASY`]) apart; easy sections
/// fill the gaps.
pub fn from_difficult(
    hard: impl IntoIterator<Item = (f64, f64)>,
    length: f64,
    min_easy: f64,
) -> Vec<Section> {
    let gap = min_easy.max(MIN_EASY);
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for (a, b) in hard {
        let (a, b) = (a.max(0.0), b.min(length));
        match merged.last_mut() {
            Some(last) if a <= last.1 + gap => last.1 = last.1.max(b),
            _ => merged.push((a, b)),
        }
    }
    let mut out = Vec::new();
    let mut s = 0.0;
    for (a, b) in merged {
        if a > s + 1e-9 {
            out.push(Section {
                kind: SectionKind::Easy,
                s0: s,
                s1: a,
            });
        }
        out.push(Section {
            kind: SectionKind::Difficult,
            s0: s.max(a),
            s1: b,
        });
        s = b;
    }
    if s < length - 1e-9 {
        out.push(Section {
            kind: SectionKind::Easy,
            s0: s,
            s1: length,
        });
    }
    out
}

/// The whole path as one difficult section: the previous method [3].
pub fn whole(path: &HandPath) -> Vec<Section> {
    vec![Section {
        kind: SectionKind::Difficult,
        s0: 0.0,
        s1: path.length,
    }]
}
