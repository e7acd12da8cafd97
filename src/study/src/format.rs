//! How the reports write numbers.

pub(crate) fn sci(x: f64) -> String {
    if x.is_infinite() {
        "diverged".into()
    } else if x.is_nan() {
        "-".into()
    } else if x == 0.0 {
        "0".into()
    } else if (1e-3..1e3).contains(&x.abs()) {
        format!("{x:.4}")
    } else {
        format!("{x:.3e}")
    }
}

pub(crate) fn opt_time(t: Option<f64>) -> String {
    t.map_or("never".into(), |x| format!("{x:.3} s"))
}

pub(crate) fn links(x: [f64; 3]) -> String {
    format!("[{}, {}, {}]", sci(x[0]), sci(x[1]), sci(x[2]))
}
