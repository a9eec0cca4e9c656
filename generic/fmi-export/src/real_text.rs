//! How a Real reads in the generated modelDescription.xml and documentation.

/// Formats a double so that it reads back bit-identical and stays short.
pub fn format_real(x: f64) -> String {
    let magnitude = x.abs();
    if x == 0.0 || (1e-4..1e7).contains(&magnitude) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
