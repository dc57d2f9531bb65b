//! Catalogue cases: `plan --check` of edited, malformed or lost plans.

use super::{case, judged, Case, M};

/// The cases of this part.
pub fn cases() -> Vec<Case> {
    vec![
        case(
            "check: model field as an array",
            "plan",
            &["--check", "e.json", "--model", M],
            &[("e.json", "EDIT_MODEL_ARRAY")],
            "e.json: model must be an object with named fields, not an array",
        ),
        // what the check cannot verify from the motion is refused when edited
        case(
            "check: method edited",
            "plan",
            &["--check", "e.json", "--model", M],
            &[("e.json", "EDIT_METHOD")],
            "the plan's method, elbow, sections or stats were edited after planning",
        ),
        case(
            "check: sections edited",
            "plan",
            &["--check", "e.json", "--model", M],
            &[("e.json", "EDIT_SECTIONS")],
            "were edited after planning",
        ),
        case(
            "check: unknown key",
            "plan",
            &["--check", "e.json", "--model", M],
            &[("e.json", "EDIT_UNKNOWN")],
            "e.json: unknown field `speed_override`",
        ),
        case(
            "check: unknown key in the model",
            "plan",
            &["--check", "e.json", "--model", M],
            &[("e.json", "EDIT_MODEL_UNKNOWN")],
            "unknown field `mesh`",
        ),
        judged(
            "check: a consistent plan over its limits",
            "plan",
            &["--check", "e.json", "--model", M],
            &[("e.json", "EDIT_MARGIN")],
            "plan check failed: torque limit",
            None,
        ),
        // plan --check
        case(
            "check: plan missing",
            "plan",
            &["--check", "nope.json", "--model", M],
            &[],
            "nope.json: No such file",
        ),
        case(
            "check: a path, not a plan",
            "plan",
            &["--check", "line.json", "--model", M],
            &[],
            "line.json: unknown field `start`",
        ),
        case(
            "check: plan as an array",
            "plan",
            &["--check", "a.json", "--model", M],
            &[("a.json", "[1, 2]")],
            "a.json: the file must be an object with named fields, not an array",
        ),
        case(
            "check: plan truncated",
            "plan",
            &["--check", "t.json", "--model", M],
            &[("t.json", "TRUNCATED_PLAN")],
            "EOF while parsing",
        ),
        case(
            "check: plan model not found",
            "plan",
            &["--check", "e.json"],
            &[("e.json", "EDIT_MODEL_GONE")],
            "was not found; looked for",
        ),
    ]
}
