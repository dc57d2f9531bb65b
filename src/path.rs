//! Hand paths f(s): sequences of lines and arcs parameterised by arc length s (m) from `start`,
//! read from the JSON format of DESIGN.md, with f, f', f'' and the signed curvature.
//!
//! A positive arc angle turns left (counter-clockwise). Outside [0, L] the path continues along
//! its end tangents as straight lines (the lead-in and lead-out of the ramps).

use crate::arm::Vec2;
use crate::error::{Error, Result};
use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One segment as written in the path file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SegmentSpec {
    /// A straight line of this length, m.
    Line(f64),
    /// A circular arc.
    Arc(ArcSpec),
}

/// A circular arc in the path file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArcSpec {
    /// Radius, m (> 0).
    pub radius: f64,
    /// Turning angle, degrees; positive turns left (counter-clockwise).
    pub angle_deg: f64,
}

/// The hand-path file (`paths/*.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathSpec {
    /// Optional name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Optional description.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Start point f(0), m.
    pub start: [f64; 2],
    /// Initial heading, degrees from +x.
    pub heading_deg: f64,
    /// Lines and arcs, in order.
    pub segments: Vec<SegmentSpec>,
    /// The arm's model file this path is made for (`--model` overrides it), relative to the
    /// working folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// Where the path lies in space, for arms with a `pose` task (the planar arm ignores it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<WorkFrame>,
}

/// The work plane of a path in space: the path's x-y plane is this frame's, placed at
/// `origin` (m, base frame) and turned by roll, pitch and yaw (degrees, about the base's x, y
/// and z in that order: R = Rz(yaw) Ry(pitch) Rx(roll)). The hand holds one orientation
/// throughout: its z axis along the frame's -z (a nozzle pointing into the plane), turned about
/// it as the arm's start key has it (`WorkFrame::hand_rotation`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkFrame {
    /// The frame's origin in the base frame (3), m.
    pub origin: [f64; 3],
    /// Roll, pitch, yaw, degrees.
    #[serde(default)]
    pub rpy_deg: [f64; 3],
}

impl WorkFrame {
    /// The base frame itself: the path in the base's x-y plane.
    pub const BASE: WorkFrame = WorkFrame {
        origin: [0.0; 3],
        rpy_deg: [0.0; 3],
    };

    /// R = Rz(yaw) Ry(pitch) Rx(roll) (3x3): frame -> base.
    pub fn rotation(&self) -> Matrix3<f64> {
        let [r, p, y] = self.rpy_deg.map(f64::to_radians);
        Rotation3::from_euler_angles(r, p, y).into_inner()
    }

    /// A path point (x, y) in the base frame (3), m: origin + R (x, y, 0).
    pub fn place(&self, f: &Vec2) -> Vector3<f64> {
        Vector3::from(self.origin) + self.direction(f)
    }

    /// A path vector (velocity or acceleration) in the base frame (3): R (x, y, 0).
    pub fn direction(&self, v: &Vec2) -> Vector3<f64> {
        self.rotation() * Vector3::new(v.x, v.y, 0.0)
    }

    /// The hand's orientation (hand -> base, 3x3) with its z axis along the frame's -z and
    /// its x axis along `x` projected onto the plane (the frame's x where `x` is nearly
    /// perpendicular to the plane): x, y = z x x, z as columns.
    pub fn hand_rotation(&self, x: &Vector3<f64>) -> Matrix3<f64> {
        let r = self.rotation();
        let z = -r.column(2).into_owned();
        let along = x - z * z.dot(x);
        let x = if along.norm() > 1e-6 {
            along.normalize()
        } else {
            r.column(0).into_owned()
        };
        Matrix3::from_columns(&[x, z.cross(&x), z])
    }

    fn check(&self) -> Result<()> {
        if self
            .origin
            .iter()
            .chain(&self.rpy_deg)
            .all(|v| v.is_finite())
        {
            return Ok(());
        }
        Err(Error::Path {
            reason: format!("frame values must be finite, got {self:?}"),
        })
    }
}

/// A compiled segment: where it starts along s and in the plane, and its curvature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Arc length at the segment's start, m.
    pub s0: f64,
    /// Segment length, m.
    pub length: f64,
    /// Start point, m.
    pub p0: Vec2,
    /// Heading at the start, rad.
    pub heading0: f64,
    /// Signed curvature, 1/m (0 on lines, +1/r on left turns, -1/r on right turns).
    pub curvature: f64,
}

/// Hand position and its arc-length derivatives at one s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Arc length, m.
    pub s: f64,
    /// f(s), m.
    pub f: Vec2,
    /// f'(s): the unit tangent.
    pub f1: Vec2,
    /// f''(s) = kappa n, 1/m.
    pub f2: Vec2,
    /// Signed curvature kappa, 1/m.
    pub curvature: f64,
    /// Index of the segment s lies on (0 before the start, the last one after the end).
    pub segment: usize,
}

/// A validated hand path.
#[derive(Debug, Clone, PartialEq)]
pub struct HandPath {
    /// The file's content, kept for the plan file.
    pub spec: PathSpec,
    /// Compiled segments, in order.
    pub segments: Vec<Segment>,
    /// Total length L, m.
    pub length: f64,
}

/// Where the path file holds objects (read by named fields only, [`crate::json`]).
pub const PATH_OBJECTS: [&str; 4] = ["", "segments[]", "segments[].arc", "frame"];

/// Largest arc radius accepted, m: beyond it the arc's closed form loses its precision
/// ((sin th - sin th0) / kappa cancels) and the arc is a line for any arm.
pub const MAX_RADIUS: f64 = 1e3;
/// Longest path accepted, m (about 0.4 m of reach: 10 m is many laps; the planner's memory
/// grows with the number of samples, L / (speed dt)).
pub const MAX_PATH_LENGTH: f64 = 10.0;
/// Shortest segment accepted, m: below it a segment is a typo or rounding noise, not geometry.
pub const MIN_SEGMENT_LENGTH: f64 = 1e-6;
/// Hand points closer to the base than this are out of reach, m.
pub const MIN_BASE_DISTANCE: f64 = 1e-3;
/// Shortest path accepted, m (about three samples at 0.3 m/s and 1 ms).
pub const MIN_PATH_LENGTH: f64 = 1e-3;

/// Length (m) and curvature (1/m) of a segment spec, validated; the reason when it is not.
fn length_and_curvature(seg: &SegmentSpec) -> std::result::Result<(f64, f64), String> {
    let (length, curvature) = match *seg {
        SegmentSpec::Line(l) => {
            if !l.is_finite() || l <= 0.0 {
                return Err(format!(
                    "line length must be positive and finite, got {l:?}"
                ));
            }
            (l, 0.0)
        }
        SegmentSpec::Arc(ArcSpec { radius, angle_deg }) => {
            if !radius.is_finite() || radius <= 0.0 {
                return Err(format!(
                    "arc radius must be positive and finite, got {radius:?}"
                ));
            }
            if radius > MAX_RADIUS {
                return Err(format!(
                    "arc radius {radius:?} m is above {MAX_RADIUS} m: write it as a line"
                ));
            }
            if !angle_deg.is_finite() || angle_deg == 0.0 || angle_deg.abs() > 360.0 {
                return Err(format!(
                    "arc angle must be finite, non-zero and within ±360°, got {angle_deg:?}"
                ));
            }
            (
                radius * angle_deg.abs().to_radians(),
                angle_deg.signum() / radius,
            )
        }
    };
    if length < MIN_SEGMENT_LENGTH {
        return Err(format!(
            "{length:.3e} m long: too short (at least {} µm)",
            MIN_SEGMENT_LENGTH * 1e6
        ));
    }
    Ok((length, curvature))
}

/// Point of a segment at local arc length `u` (m); u may leave [0, length] on straight ends.
fn segment_point(seg: &Segment, u: f64) -> (Vec2, Vec2, Vec2) {
    let k = seg.curvature;
    let th = seg.heading0 + k * u;
    let t = Vec2::new(th.cos(), th.sin());
    let n = Vec2::new(-th.sin(), th.cos());
    let f = if k == 0.0 {
        seg.p0 + u * t
    } else {
        // f = p0 + ((sin th - sin th0) / k, -(cos th - cos th0) / k)
        let th0 = seg.heading0;
        seg.p0 + Vec2::new((th.sin() - th0.sin()) / k, -(th.cos() - th0.cos()) / k)
    };
    // f' = t, f'' = k n
    (f, t, k * n)
}

impl HandPath {
    /// Reads and validates a path file.
    pub fn from_file(path: &Path) -> Result<HandPath> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        HandPath::from_json(&text, &path.display().to_string())
    }

    /// Parses and validates a path from JSON text; `what` names the source in errors.
    pub fn from_json(text: &str, what: &str) -> Result<HandPath> {
        let spec: PathSpec = crate::json::from_named(text, what, &PATH_OBJECTS)?;
        HandPath::from_spec(spec)
    }

    /// Validates a spec and compiles its segments.
    pub fn from_spec(spec: PathSpec) -> Result<HandPath> {
        if let Some(frame) = &spec.frame {
            frame.check()?;
        }
        if !spec.start.iter().all(|v| v.is_finite()) {
            return Err(Error::Path {
                reason: format!("start must be finite, got {:?}", spec.start),
            });
        }
        // a start farther than the longest path from the base: no arm's reach is that long
        let from_base = spec.start[0].hypot(spec.start[1]);
        if from_base > MAX_PATH_LENGTH {
            return Err(Error::Path {
                reason: format!(
                    "start is {from_base:.4e} m from the base: farther than {MAX_PATH_LENGTH} m is not within an arm's reach"
                ),
            });
        }
        if !(spec.heading_deg.is_finite() && spec.heading_deg.abs() <= 360.0) {
            return Err(Error::Path {
                reason: format!(
                    "heading_deg must be an angle within ±360°, got {:?}",
                    spec.heading_deg
                ),
            });
        }
        if spec.segments.is_empty() {
            return Err(Error::Path {
                reason: "no segments".into(),
            });
        }
        let mut segments = Vec::with_capacity(spec.segments.len());
        let (mut s, mut p, mut heading) = (
            0.0,
            Vec2::new(spec.start[0], spec.start[1]),
            spec.heading_deg.to_radians(),
        );
        let count = spec.segments.len();
        for (i, seg) in spec.segments.iter().enumerate() {
            let (length, curvature) =
                length_and_curvature(seg).map_err(|reason| Error::PathSegment {
                    number: i + 1,
                    count,
                    reason,
                })?;
            let compiled = Segment {
                s0: s,
                length,
                p0: p,
                heading0: heading,
                curvature,
            };
            p = segment_point(&compiled, length).0;
            heading += curvature * length;
            s += length;
            segments.push(compiled);
        }
        if s > MAX_PATH_LENGTH {
            return Err(Error::Path {
                reason: format!(
                    "the path is {s:.4e} m long: longer than {MAX_PATH_LENGTH} m is not a path \
                     within this arm's reach (split it)"
                ),
            });
        }
        if s < MIN_PATH_LENGTH {
            return Err(Error::Path {
                reason: format!(
                    "the path is {:.3e} m long: too short to plan (at least {} mm)",
                    s,
                    MIN_PATH_LENGTH * 1e3
                ),
            });
        }
        Ok(HandPath {
            spec,
            segments,
            length: s,
        })
    }

    /// Index of the segment that holds s: s0 <= s < s0 + length, the last one for s >= L.
    pub fn segment_index(&self, s: f64) -> usize {
        // the last segment starting at or before s, by bisection (the starts never decrease)
        self.segments
            .partition_point(|seg| seg.s0 <= s)
            .saturating_sub(1)
    }

    /// f, f', f'' and curvature at s (m), taking the piece that starts at s where the curvature
    /// jumps (the right limit). Before 0 and from L on the path continues straight along its end
    /// tangent (curvature 0 there).
    pub fn point(&self, s: f64) -> PathPoint {
        if s < 0.0 {
            return self.extension(s, 0);
        }
        if s >= self.length {
            return self.extension(s, self.segments.len() - 1);
        }
        self.on_segment(s, self.segment_index(s))
    }

    /// The path's point nearest to `p` (m) near arc length `guess` (m): a few steps of
    /// s <- s + (p - f(s)) . f'(s), the foot of the perpendicular (exact on a line, converging
    /// on an arc), on the path or its straight extensions beyond either end; returns
    /// (s, |p - f(s)|).
    pub fn nearest(&self, p: Vec2, guess: f64) -> (f64, f64) {
        let mut s = guess;
        for _ in 0..4 {
            let at = self.point(s);
            s += (p - at.f).dot(&at.f1);
        }
        (s, (p - self.point(s).f).norm())
    }

    /// As [`HandPath::point`] but taking the piece that ends at s (the left limit).
    pub fn point_left(&self, s: f64) -> PathPoint {
        if s <= 0.0 {
            return self.extension(s, 0);
        }
        if s > self.length {
            return self.extension(s, self.segments.len() - 1);
        }
        // the last segment starting before s, by bisection
        let i = self
            .segments
            .partition_point(|seg| seg.s0 < s)
            .saturating_sub(1);
        self.on_segment(s, i)
    }

    fn on_segment(&self, s: f64, i: usize) -> PathPoint {
        let seg = &self.segments[i];
        let (f, f1, f2) = segment_point(seg, s - seg.s0);
        PathPoint {
            s,
            f,
            f1,
            f2,
            curvature: seg.curvature,
            segment: i,
        }
    }

    /// The straight extension beyond the start (segment 0, s < 0) or the end (last segment).
    fn extension(&self, s: f64, i: usize) -> PathPoint {
        let seg = &self.segments[i];
        let end_u = if i == 0 && s <= 0.0 { 0.0 } else { seg.length };
        let (pe, te, _) = segment_point(seg, end_u);
        PathPoint {
            s,
            f: pe + (s - seg.s0 - end_u) * te,
            f1: te,
            f2: Vec2::zeros(),
            curvature: 0.0,
            segment: i,
        }
    }

    /// Arc lengths (m) where the curvature jumps, including 0 and L when the path starts or ends
    /// on an arc (its straight extensions have curvature 0).
    pub fn curvature_jumps(&self) -> Vec<f64> {
        let mut jumps = Vec::new();
        if self.segments[0].curvature != 0.0 {
            jumps.push(0.0);
        }
        jumps.extend(self.junctions());
        if self.segments[self.segments.len() - 1].curvature != 0.0 {
            jumps.push(self.length);
        }
        jumps
    }

    /// Arc lengths (m) of the interior junctions where the curvature jumps.
    pub fn junctions(&self) -> Vec<f64> {
        self.segments
            .windows(2)
            .filter(|w| w[0].curvature != w[1].curvature)
            .map(|w| w[1].s0)
            .collect()
    }

    /// Checks that every point (sampled every `step` m and at every segment end) is inside a
    /// planar arm's reachable annulus about its base, radii `(rmin, rmax)` (m; and not within
    /// [`MIN_BASE_DISTANCE`] of the base); the first point out of reach is reported with its s.
    pub fn check_reach(&self, (rmin, rmax): (f64, f64), step: f64) -> Result<()> {
        let n = (self.length / step).ceil().max(1.0) as usize;
        let samples = (0..=n).map(|k| self.length * k as f64 / n as f64);
        let ends = self.segments.iter().map(|seg| seg.s0);
        for s in samples.chain(ends) {
            let f = self.point(s).f;
            let d = f.norm();
            // the arm folds onto itself near the base: points closer than 1 mm are refused
            let inner = rmin.max(MIN_BASE_DISTANCE);
            if d < inner || d > rmax {
                let fold = if inner > rmin {
                    format!(
                        " (no closer than {} mm: the arm folds onto itself there)",
                        MIN_BASE_DISTANCE * 1e3
                    )
                } else {
                    String::new()
                };
                return Err(Error::Unreachable {
                    s,
                    x: f.x,
                    y: f.y,
                    reason: format!(
                        "{:.3} mm from the base, the hand reaches {:.3} to {:.3} mm{fold}",
                        d * 1e3,
                        inner * 1e3,
                        rmax * 1e3
                    ),
                });
            }
        }
        Ok(())
    }

    /// The model file a run on this path uses: `given` (`--model`), else the path's own
    /// `model`, else the default arm.
    pub fn model_file(&self, given: Option<&Path>) -> std::path::PathBuf {
        given
            .map(Path::to_path_buf)
            .or_else(|| self.spec.model.as_ref().map(std::path::PathBuf::from))
            .unwrap_or_else(|| crate::arm::DEFAULT_MODEL.into())
    }

    /// Whether this path is made for the arm of `model` (a model file): its own model (the
    /// "model" field, else models/arm3.xml) is that file, however either is named.
    pub fn made_for(&self, model: &Path) -> bool {
        let own = self.model_file(None);
        match (own.canonicalize(), model.canonicalize()) {
            (Ok(a), Ok(b)) => a == b,
            _ => own == model,
        }
    }

    /// Human-readable name: the spec's name, or "path".
    pub fn name(&self) -> &str {
        self.spec.name.as_deref().unwrap_or("path")
    }
}
