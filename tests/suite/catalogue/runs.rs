//! Catalogue cases: `sim` and `validate`: their plans, settings, destinations and judged runs.

use super::{case, judged, Case, M};

/// `sim` of the plan with the servo range r.toml (`files`: what the run's folder holds).
const fn range_case(
    name: &'static str,
    files: &'static [(&'static str, &'static str)],
    message: &'static str,
) -> Case {
    const ARGS: [&str; 7] = [
        "plan.json",
        "--model",
        M,
        "--out",
        "run",
        "--servo-range",
        "r.toml",
    ];
    case(name, "sim", &ARGS, files, message)
}

/// The cases of this part.
pub fn cases() -> Vec<Case> {
    vec![
        case(
            "validate over its own path",
            "validate",
            &["line.json", "--model", M, "-o", "line.json"],
            &[],
            "line.json: refusing to write over line.json, an input of this run",
        ),
        case(
            "sim: elbow edited",
            "sim",
            &["e.json", "--model", M, "--out", "r"],
            &[("e.json", "EDIT_ELBOW")],
            "the plan's method, elbow, sections or stats were edited after planning",
        ),
        judged(
            "sim: a slow current loop trips the gate",
            "sim",
            &[
                "plan.json",
                "--model",
                M,
                "--config",
                "s.toml",
                "--out",
                "run",
            ],
            &[("s.toml", "current_lag = 0.02\n")],
            "FAIL: joint",
            Some("run"),
        ),
        case(
            "sim: --out .",
            "sim",
            &["plan.json", "--model", M, "--out", "."],
            &[],
            "names no file or folder of its own",
        ),
        case(
            "sim: velocity_ki of 1e300",
            "sim",
            &[
                "plan.json",
                "--model",
                M,
                "--config",
                "k.toml",
                "--out",
                "r",
            ],
            &[("k.toml", "velocity_ki = [1e300, 6.0, 0.6]\n")],
            "invalid setting velocity_ki = 1e300: 0 to 1e7 N m/rad",
        ),
        // sim
        range_case(
            "sim: servo range low above high",
            &[("r.toml", "gain_scale = [2.0, 0.5]\n")],
            "invalid setting gain_scale = 0.5: 0.001 <= low <= high <= 100",
        ),
        range_case(
            "sim: servo range unknown key",
            &[("r.toml", "gains = [1.0, 2.0]\n")],
            "unknown field `gains`, expected one of `gain_scale`",
        ),
        range_case("sim: servo range missing", &[], "r.toml: No such file"),
        range_case(
            "sim: servo range high end out of bounds",
            &[("r.toml", "gain_scale = [1.0, 200.0]\n")],
            "invalid setting gain_scale = 200: 0.001 <= low <= high <= 100",
        ),
        case(
            "sim: servo range doubles a gain past its largest",
            "sim",
            &[
                "plan.json",
                "--model",
                M,
                "--config",
                "k.toml",
                "--out",
                "run",
                "--servo-range",
            ],
            &[("k.toml", "velocity_kp = [6e4, 6e4, 6e4]\n")],
            "at the servo range's gains x2, current lag 0.1 ms, 8192 counts/rev, friction x0.8: \
             invalid setting velocity_kp = 120000",
        ),
        case(
            "sim: servo range refused before planning",
            "sim",
            &["--model", M, "--servo-range=r.toml"],
            &[("r.toml", "gain_scale = [0.0, 1.0]\n")],
            "invalid setting gain_scale = 0: 0.001 <= low <= high <= 100",
        ),
        case(
            "validate: servo range low above high",
            "validate",
            &["line.json", "--model", M, "--servo-range=r.toml"],
            &[("r.toml", "friction_scale = [1.2, 0.8]\n")],
            "invalid setting friction_scale = 0.8: 0 <= low <= high <= 100",
        ),
        case(
            "sim: plan missing",
            "sim",
            &["nope.json", "--model", M, "--out", "run"],
            &[],
            "nope.json: No such file",
        ),
        case(
            "sim: hand speed edited",
            "sim",
            &["e.json", "--model", M, "--out", "run"],
            &[("e.json", "EDIT_SPEED")],
            "plan check failed: path phase off its constant-speed s",
        ),
        case(
            "sim: sigma edited",
            "sim",
            &["e.json", "--model", M, "--out", "run"],
            &[("e.json", "EDIT_SIGMA")],
            "Rx, Rv inconsistent with q, qd",
        ),
        case(
            "sim: another model",
            "sim",
            &["e.json", "--model", M, "--out", "run"],
            &[("e.json", "EDIT_HASH")],
            "made for another model",
        ),
        case(
            "sim: null in a plan",
            "sim",
            &["e.json", "--model", M, "--out", "run"],
            &[("e.json", "EDIT_NULL")],
            "invalid type: null",
        ),
        case(
            "sim: --out is a file",
            "sim",
            &["plan.json", "--model", M, "--out", "f"],
            &[("f", "mine")],
            "refusing to replace this with a results folder: it is a regular file",
        ),
        case(
            "sim: --out holds other files",
            "sim",
            &["plan.json", "--model", M, "--out", "d"],
            &[("d/", ""), ("d/mine.txt", "mine")],
            "refusing to replace this folder: it holds mine.txt",
        ),
        case(
            "sim: settings missing",
            "sim",
            &["plan.json", "--model", M, "--config", "s.toml"],
            &[],
            "s.toml: No such file",
        ),
        case(
            "sim: settings not TOML",
            "sim",
            &["plan.json", "--model", M, "--config", "s.toml"],
            &[("s.toml", "x = = 1")],
            "TOML parse error at line 1",
        ),
        case(
            "sim: unknown setting",
            "sim",
            &["plan.json", "--model", M, "--config", "s.toml"],
            &[("s.toml", "curent_lag = 1\n")],
            "unknown field `curent_lag`",
        ),
        case(
            "sim: negative current lag",
            "sim",
            &["plan.json", "--model", M, "--config", "s.toml"],
            &[("s.toml", "current_lag = -1e-3\n")],
            "current_lag = -0.001: must be finite and >= 0",
        ),
        case(
            "sim: fig6 point of one number",
            "sim",
            &["--scenario", "fig6", "--point", "0.5"],
            &[],
            "expected two numbers",
        ),
        case(
            "sim: fig6 point out of reach",
            "sim",
            &[
                "--scenario",
                "fig6",
                "--point",
                "0.5,0",
                "--model",
                M,
                "--out",
                "f6",
            ],
            &[],
            "is out of reach",
        ),
        // validate
        case(
            "validate: output without .json",
            "validate",
            &["line.json", "--model", M, "-o", "v"],
            &[],
            "must end in .json",
        ),
        case(
            "validate: output is a folder",
            "validate",
            &["line.json", "--model", M, "-o", "v.json"],
            &[("v.json/", "")],
            "it is a folder",
        ),
        case(
            "validate: results folder holds other files",
            "validate",
            &["line.json", "--model", M, "-o", "v.json"],
            &[("v/", ""), ("v/mine.txt", "mine")],
            "it holds mine.txt",
        ),
        case(
            "validate: margins reversed",
            "validate",
            &["line.json", "--model", M, "--margins", "0.3", "0.1"],
            &[],
            "the first (smallest) margin must be below the second",
        ),
        case(
            "validate: negative margin",
            "validate",
            &["line.json", "--model", M, "--margins", "-0.1", "0.3"],
            &[],
            "each margin must be in [0, 1)",
        ),
        case(
            "validate: zero resolution",
            "validate",
            &["line.json", "--model", M, "--resolution", "0"],
            &[],
            "invalid setting margin resolution = 0",
        ),
        case(
            "validate: path missing",
            "validate",
            &["nope.json", "--model", M],
            &[],
            "nope.json: No such file",
        ),
        case(
            "validate: unknown setting",
            "validate",
            &["line.json", "--model", M, "--config", "s.toml"],
            &[("s.toml", "kp = 1\n")],
            "unknown field `kp`",
        ),
    ]
}
