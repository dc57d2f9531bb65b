//! Numbers as messages show them: a leaf of `error`, used by its enums.

/// A number as a message shows it: as written for 1e-4 <= |x| < 1e9 (and 0), else in
/// scientific notation (never a 300-digit decimal).
pub(crate) fn shown(x: f64) -> String {
    if x == 0.0 || (1e-4..1e9).contains(&x.abs()) || !x.is_finite() {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}
