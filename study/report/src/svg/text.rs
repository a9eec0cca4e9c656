//! How much room a line of text takes, and breaking a title into lines that fit.
//!
//! An SVG names its font family but the viewer picks the font, so a width can only be
//! estimated. The estimate uses the advance widths of DejaVu Sans, the font a Linux
//! viewer substitutes for "Helvetica, Arial, sans-serif" when neither is installed and
//! the widest of the three: text laid out with it has room in Helvetica or Arial too.

/// Advance widths of DejaVu Sans for U+0020…U+007E, in font units of [`UNITS_PER_EM`]
/// (from the font's `hmtx` table).
const ASCII: [u16; 95] = [
    651, 821, 942, 1716, 1303, 1946, 1597, 563, 799, 799, 1024, 1716, // ' '…'+'
    651, 739, 651, 690, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, // ','…'7'
    1303, 1303, 690, 690, 1716, 1716, 1716, 1087, 2048, 1401, 1405, 1430, // '8'…'C'
    1577, 1294, 1178, 1587, 1540, 604, 604, 1343, 1141, 1767, 1532, 1612, // 'D'…'O'
    1235, 1612, 1423, 1300, 1251, 1499, 1401, 2025, 1403, 1251, 1403, 799, // 'P'…'['
    690, 799, 1716, 1024, 1024, 1255, 1300, 1126, 1300, 1260, 721, 1300, // '\\'…'g'
    1298, 569, 569, 1186, 569, 1995, 1298, 1253, 1300, 1300, 842, 1067, // 'h'…'s'
    803, 1298, 1212, 1675, 1212, 1212, 1075, 1303, 690, 1303, 1716, // 't'…'~'
];

const UNITS_PER_EM: f64 = 2048.0;

/// The advance width of `c` in DejaVu Sans (font units); characters it is not given
/// for count as wide as the widest letters, so an unknown one never makes a box too
/// small.
fn advance(c: char) -> u16 {
    match c {
        ' '..='~' => ASCII[c as usize - 0x20],
        // Combining marks (the hat of K̂) take no room of their own.
        '\u{0300}'..='\u{036F}' => 0,
        '⁰' | '¹' | '²' | '³' | '⁴' | '⁵' | '⁶' | '⁷' | '⁸' | '⁹' | '₀' | '₁' | '₂' => {
            821
        }
        'ᵀ' | 'ʸ' => 788,
        'ˣ' | 'ₑ' => 909,
        '⁻' => 1081,
        '·' | '’' | '\u{a0}' => 651,
        '–' | '°' | 'ˆ' => 1024,
        'µ' => 1303,
        'α'..='ω' => 1350,
        '—' => 2048,
        _ => 1843,
    }
}

/// Width (px) of `text` set in `size` px, bold or not.
pub fn width(text: &str, size: f64, bold: bool) -> f64 {
    let em: f64 = text
        .chars()
        .map(|c| {
            let w = f64::from(advance(c)) / UNITS_PER_EM;
            // DejaVu Sans Bold is at most this much wider, glyph by glyph.
            if bold && w > 0.0 { 1.1 * w + 0.05 } else { w }
        })
        .sum();
    em * size
}

/// How far the ink of a line reaches above its baseline and below it, as fractions
/// of the font size (capitals and ascenders, descenders).
pub const ASCENT: f64 = 0.8;
pub const DESCENT: f64 = 0.24;

/// `text` broken at spaces into lines no wider than `max` px; a word longer than `max`
/// stays whole on its own line (the figure check then reports it).
pub fn wrap(text: &str, size: f64, bold: bool, max: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    for word in text.split(' ').filter(|w| !w.is_empty()) {
        let candidate = if current.is_empty() {
            word.to_owned()
        } else {
            format!("{current} {word}")
        };
        if current.is_empty() || width(&candidate, size, bold) <= max {
            current = candidate;
        } else {
            lines.push(std::mem::replace(&mut current, word.to_owned()));
        }
    }
    if !current.is_empty() || lines.is_empty() {
        lines.push(current);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widths_follow_the_font() {
        // "0.5": two digits and a full stop of DejaVu Sans at 10 px.
        assert!(
            (width("0.5", 10.0, false) - 10.0 * (1303.0 + 651.0 + 1303.0) / 2048.0).abs() < 1e-9
        );
        assert!(width("0.5", 10.0, true) > width("0.5", 10.0, false));
        // The hat of K̂ adds nothing; an unknown character counts wide.
        assert_eq!(width("K\u{0302}", 10.0, false), width("K", 10.0, false));
        assert_eq!(width("✓", 10.0, false), 18430.0 / 2048.0);
    }

    #[test]
    fn wrapping_fills_lines_up_to_the_width() {
        let text = "normal force-error std after first contact";
        let max = width("normal force-error std", 11.0, false);
        assert_eq!(
            wrap(text, 11.0, false, max),
            ["normal force-error std", "after first contact"]
        );
        assert_eq!(wrap(text, 11.0, false, 1e4), [text]);
        assert_eq!(wrap("", 11.0, false, 10.0), [""]);
        // A word wider than the line keeps a line of its own.
        assert_eq!(
            wrap("a unbreakable b", 11.0, false, 20.0),
            ["a", "unbreakable", "b"]
        );
    }
}
