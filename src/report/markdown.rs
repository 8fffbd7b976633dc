//! Markdown building blocks of `report.md` (GitHub-flavoured: pipe tables): text with its
//! markup characters escaped, code spans, percent-encoded link targets, pipe tables and
//! numbers rounded for reading.

use std::fmt::Write as _;

/// `s` as plain text: the ASCII punctuation Markdown reads as markup is backslash-escaped
/// and line breaks become spaces, so a check name such as `2*x > y_1` shows as written.
pub fn text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let chars: Vec<char> = s.chars().collect();
    for (i, &c) in chars.iter().enumerate() {
        // An underscore inside a word (`peak1_mpa`) is no emphasis in GitHub's Markdown.
        let in_word = |k: Option<usize>| k.and_then(|k| chars.get(k)).is_some_and(|c| c.is_alphanumeric());
        match c {
            '_' if in_word(i.checked_sub(1)) && in_word(Some(i + 1)) => out.push(c),
            '\\' | '`' | '*' | '_' | '[' | ']' | '<' | '>' | '#' | '~' => {
                out.push('\\');
                out.push(c);
            }
            '\r' | '\n' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// `s` as a code span, fenced by more backticks than the longest run in it (line breaks
/// become spaces).
pub fn code(s: &str) -> String {
    let s = s.replace(['\r', '\n'], " ");
    let longest = s.split(|c| c != '`').map(str::len).max().unwrap_or(0);
    let fence = "`".repeat(longest + 1);
    // A space keeps a leading or trailing backtick apart from the fence.
    let pad = if s.starts_with('`') || s.ends_with('`') {
        " "
    } else {
        ""
    };
    format!("{fence}{pad}{s}{pad}{fence}")
}

/// A relative link target: every byte but the unreserved ones and `/` percent-encoded, so
/// that a path with spaces or brackets still links.
pub fn link(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    for b in path.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            out.push(b as char);
        } else {
            let _ = write!(out, "%{b:02X}");
        }
    }
    out
}

/// The inverse of [`link`]: `%XX` decoded (tests read the page's links back with it).
pub fn unlink(target: &str) -> String {
    let bytes = target.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok());
        match (bytes[i], hex.and_then(|h| u8::from_str_radix(h, 16).ok())) {
            (b'%', Some(b)) => {
                out.push(b);
                i += 3;
            }
            (b, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// A pipe table of cells already in Markdown ([`text`], [`code`]); a `|` in a cell is
/// escaped, so it stays in its column.
pub fn table(headers: &[String], rows: &[Vec<String>]) -> String {
    let cell = |s: &str| s.replace('|', "\\|");
    let line = |cells: &mut dyn Iterator<Item = &String>| {
        let mut s = String::from("|");
        for c in cells {
            let _ = write!(s, " {} |", cell(c));
        }
        s + "\n"
    };
    let mut out = line(&mut headers.iter());
    out += "|";
    out += &" --- |".repeat(headers.len());
    out += "\n";
    for r in rows {
        out += &line(&mut r.iter());
    }
    out
}

/// A number as a reader wants it in a table: integers in full, four significant digits
/// from 0.001 to 100 000, scientific notation (four digits) beyond.
pub fn number(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if x.fract() == 0.0 && a < 1e7 {
        return format!("{x:.0}");
    }
    if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.decimals$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.')
        } else {
            &s
        };
        return s.to_string();
    }
    format!("{x:.3e}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_at_a_glance() {
        let cases = [
            (4.6615838748090725, "4.662"),
            (138.330078125, "138.3"),
            (51.797996582, "51.8"),
            (179.99999999999997, "180"),
            (31.0, "31"),
            (0.16666666666666655, "0.1667"),
            (-0.0012346, "-0.001235"),
            (3.3794232831176475e-9, "3.379e-9"),
            (12345.67, "12346"),
            (2.5e6, "2500000"),
            (2.5e9, "2.500e9"),
            (0.0, "0"),
            (f64::NAN, "NaN"),
        ];
        for (x, want) in cases {
            assert_eq!(number(x), want, "{x}");
        }
    }

    #[test]
    fn text_code_and_links_survive_markdown() {
        assert_eq!(text("2*x > y_1 [a] _b_"), "2\\*x \\> y_1 \\[a\\] \\_b\\_");
        assert_eq!(text("two\nlines"), "two lines");
        assert_eq!(code("a ≤ b"), "`a ≤ b`");
        assert_eq!(code("x`y"), "``x`y``");
        assert_eq!(code("`x"), "`` `x ``");
        let path = "plots/profile_A B(1)_ev.png";
        assert_eq!(link(path), "plots/profile_A%20B%281%29_ev.png");
        assert_eq!(unlink(&link(path)), path);
        assert_eq!(unlink("plots/%E2%80%93.png"), "plots/–.png");
    }

    #[test]
    fn table_cells_keep_their_columns() {
        let t = table(&["a".into(), "b".into()], &[vec!["x|y".into(), code("p | q")]]);
        assert_eq!(t, "| a | b |\n| --- | --- |\n| x\\|y | `p \\| q` |\n");
    }
}
