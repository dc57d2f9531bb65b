//! Why a search stopped, as named causes: which limit binds, and where and why an attempt, a
//! path or a whole method found no motion (ruckig's `result.hpp`: one named result per cause).
//! Errors, progress lines and `--bound` format them; tests match the variants. A leaf module.

use std::fmt;

/// Which limit of which joint binds (joints counted from 1 when shown).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Binding {
    /// The torque limits (13) leave no admissible Ra: joint `lower` sets F_tau, joint `upper`
    /// sets G_tau (indices from 0; None when unbounded), `width` = G_tau - F_tau, rad/s^2.
    Torque {
        /// Joint whose limit sets the lower bound F_tau.
        lower: Option<usize>,
        /// Joint whose limit sets the upper bound G_tau.
        upper: Option<usize>,
        /// G_tau - F_tau, rad/s^2 (negative: no Ra).
        width: f64,
    },
    /// A joint's velocity limit (14) (index from 0).
    Velocity {
        /// The joint.
        joint: Option<usize>,
    },
    /// The hand point is outside the arm's workspace for the state.
    Workspace,
    /// Nothing binds below the bound's cap.
    None,
    /// No limit was found to bind (a NaN margin): written as an empty field.
    Unnamed,
}

/// A joint index from 0 as shown (from 1), or "-".
fn joint(j: Option<usize>) -> String {
    j.map_or("-".to_string(), |j| (j + 1).to_string())
}

impl Binding {
    /// The short form of `bound.csv`: "torque j2/j1", "velocity j1", "workspace",
    /// "none below the cap".
    pub fn short(&self) -> String {
        match self {
            Binding::Torque { lower, upper, .. } => {
                format!("torque j{}/j{}", joint(*lower), joint(*upper))
            }
            Binding::Velocity { joint: j } => format!("velocity j{}", joint(*j)),
            Binding::Workspace => "workspace".into(),
            Binding::None => "none below the cap".into(),
            Binding::Unnamed => String::new(),
        }
    }
}

impl serde::Serialize for Binding {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.short())
    }
}

impl fmt::Display for Binding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Binding::Torque {
                lower,
                upper,
                width,
            } => write!(
                f,
                "torque limits: joint {} sets F_tau, joint {} sets G_tau, width {width:.1} rad/s^2",
                joint(*lower),
                joint(*upper)
            ),
            Binding::Velocity { joint: j } => write!(f, "joint {} velocity limit", joint(*j)),
            Binding::Workspace => f.write_str("outside the workspace"),
            Binding::None => f.write_str("nothing binds"),
            Binding::Unnamed => f.write_str("no limit named"),
        }
    }
}

/// Why no motion was found at some place (see [`Failure`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// A limit binds: no admissible Ra is left.
    Limit(Binding),
    /// An edge state lies outside the operational area.
    OutsideOperationalArea,
    /// No edge state of the grid lies in the operational area.
    NoEdgeState,
    /// No connection over the easy section reaches the edge state.
    NoConnection,
    /// No ramp from rest reaches the start the edge state's motion needs.
    NoRampToStart,
    /// A path without a difficult section: no natural path from the start follows it.
    NoNaturalPath,
    /// No piece reaches the free end from the last difficult section.
    NoFreeEnd,
    /// Complete motions exist, but none has ramps from and to rest within the limits.
    NoRamps,
    /// Ra = 0 from every initial Rx breaks a limit.
    NaturalBreaksLimit,
    /// Ra = 0 motions complete the path, but no ramp meets one within the limits.
    NaturalWithoutRamps,
    /// The viable set over (Rx, Rv) is empty at the place.
    ViableSetEmpty,
    /// The viable sets hold a start at rest, but no motion was extracted through them.
    NotExtracted,
    /// The viable set reaches the ramp-in's start, but holds no state at rest there (Rv = 0).
    NoViableRest,
    /// The planned start state is outside the operational area.
    StartOutside,
    /// The planned motion does not replay within the limits.
    NoReplay,
    /// No ramp-in from rest meets the planned start state.
    NoRampIn,
    /// No ramp-out to rest from the planned final state.
    NoRampOut,
    /// No speed was tried.
    NothingTried,
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = match self {
            Stop::Limit(b) => return write!(f, "{b}"),
            Stop::OutsideOperationalArea => "edge state outside the operational area",
            Stop::NoEdgeState => "no edge state in the operational area",
            Stop::NoConnection => "no connection over the easy section reaches this edge state",
            Stop::NoRampToStart => {
                "no ramp from rest reaches the start this edge state's motion needs"
            }
            Stop::NoNaturalPath => {
                "no natural path from a start at rest in Rv follows the easy path"
            }
            Stop::NoFreeEnd => "no free end from the last difficult section",
            Stop::NoRamps => "no ramp from or to rest meets the motion within the limits",
            Stop::NaturalBreaksLimit => "Ra = 0 from every initial Rx breaks a limit",
            Stop::NaturalWithoutRamps => {
                "no ramp from rest to s0, or back to rest from the end, meets an Ra = 0 motion \
                 within the limits"
            }
            Stop::ViableSetEmpty => "the viable set over (Rx, Rv) is empty there",
            Stop::NotExtracted => {
                "the viable sets hold a start at rest, but no motion within the limits was \
                 extracted through them"
            }
            Stop::NoViableRest => {
                "the viable set reaches the ramp-in's start but holds no state at rest there"
            }
            Stop::StartOutside => "the planned start state is outside the operational area",
            Stop::NoReplay => "the planned motion does not replay within the limits",
            Stop::NoRampIn => {
                "no ramp-in from rest meets the planned start state within the limits"
            }
            Stop::NoRampOut => "no ramp-out to rest from the planned final state within the limits",
            Stop::NothingTried => "no speed tried",
        };
        f.write_str(text)
    }
}

/// Where (arc length s, m) and why the deepest attempt stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure {
    /// Arc length, m.
    pub s: f64,
    /// Why.
    pub stop: Stop,
}
