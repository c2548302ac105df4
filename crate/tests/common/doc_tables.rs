//! The tables of the README and docs/ pages as the tests that tie their numbers to the code
//! read them: a table found by the first cells of its header, its rows as cells, and a
//! printed number compared with the code's at the precision it is printed with. A test
//! includes this with `#[path = "common/doc_tables.rs"] mod doc_tables;`.
#![allow(dead_code)]

/// One Markdown table: its header's cells and its rows' cells, trimmed, `\|` read as `|`.
#[derive(Debug)]
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// The rows whose first cells are `key`, in order.
    pub fn rows_keyed(&self, key: &[&str]) -> Vec<&Vec<String>> {
        self.rows
            .iter()
            .filter(|r| r.len() >= key.len() && r.iter().zip(key).all(|(c, k)| c == k))
            .collect()
    }

    /// The one row whose first cells are `key`.
    pub fn row(&self, key: &[&str]) -> &Vec<String> {
        let rows = self.rows_keyed(key);
        assert_eq!(
            rows.len(),
            1,
            "one row {key:?} in the table {:?}",
            self.header
        );
        rows[0]
    }
}

fn cells(line: &str) -> Vec<String> {
    let line = line.trim().trim_start_matches('|').trim_end_matches('|');
    line.replace("\\|", "\u{0}")
        .split('|')
        .map(|c| c.replace('\u{0}', "|").trim().to_string())
        .collect()
}

/// The table of `doc` whose header begins with the cells `header_start`.
pub fn table(doc: &str, header_start: &[&str]) -> Table {
    let lines: Vec<&str> = doc.lines().collect();
    let mut found = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        if !line.trim_start().starts_with('|') {
            continue;
        }
        if i > 0 && lines[i - 1].trim_start().starts_with('|') {
            continue; // not a table's first line
        }
        let header = cells(line);
        if header.len() >= header_start.len()
            && header.iter().zip(header_start).all(|(c, h)| c == h)
        {
            found.push(i);
        }
    }
    assert_eq!(
        found.len(),
        1,
        "one table whose header begins {header_start:?}"
    );
    let i = found[0];
    let header = cells(lines[i]);
    assert!(
        lines[i + 1].trim_start().starts_with("|-") || lines[i + 1].trim_start().starts_with("|:"),
        "a separator line under {header:?}"
    );
    let rows = lines[i + 2..]
        .iter()
        .take_while(|l| l.trim_start().starts_with('|'))
        .map(|l| cells(l))
        .collect::<Vec<_>>();
    for r in &rows {
        assert_eq!(r.len(), header.len(), "row {r:?} has the header's cells");
    }
    Table { header, rows }
}

/// `value` written with the digits of `shown`: as many decimals, in exponent form if `shown`
/// is ("9.6e-4" -> `{:.1e}`).
pub fn at_precision_of(shown: &str, value: f64) -> String {
    if let Some((mantissa, _)) = shown.split_once('e') {
        let d = mantissa.split_once('.').map_or(0, |(_, f)| f.len());
        format!("{value:.d$e}")
    } else {
        let d = shown.split_once('.').map_or(0, |(_, f)| f.len());
        format!("{value:.d$}")
    }
}

/// Asserts that the printed number `shown` is `value` at the precision printed.
pub fn assert_shown(shown: &str, value: f64, what: &str) {
    assert_eq!(
        shown,
        at_precision_of(shown, value),
        "{what}: printed {shown}, the code gives {value}"
    );
}

/// Asserts that the printed number `shown` is `value`: at the precision printed for a plain
/// decimal or exponent, exactly for a whole number written with grouped digits, a power of
/// two or a product (`10 001`, `2^53 - 1`, `101 x 101`).
pub fn assert_number(shown: &str, value: f64, what: &str) {
    if shown.parse::<f64>().is_ok() {
        assert_shown(shown, value, what);
    } else {
        assert_eq!(number(shown), value, "{what}: printed {shown}");
    }
}

/// A number as the docs write it: `0.05`, `-10`, `1e-6`, `10 001` (thousands grouped by a
/// space), `2^53 - 1`, `101 x 101`.
pub fn number(text: &str) -> f64 {
    let t = text.trim();
    if let Some(exp) = t.strip_prefix("2^").and_then(|r| r.strip_suffix(" - 1")) {
        return 2f64.powi(exp.parse().expect("a power of two")) - 1.0;
    }
    if let Some((a, b)) = t.split_once(" x ") {
        return number(a) * number(b);
    }
    let mut parts = t.split(' ');
    let mut digits = parts.next().unwrap_or("").to_string();
    for group in parts {
        assert!(
            group.len() == 3 && group.bytes().all(|b| b.is_ascii_digit()),
            "a number: {text:?}"
        );
        digits.push_str(group);
    }
    digits
        .parse()
        .unwrap_or_else(|_| panic!("a number: {text:?}"))
}

/// The number at the start of `text` and what follows it (a unit, words): `"86000 m"` ->
/// (`"86000"`, `"m"`). The number's text is kept, for its precision.
pub fn leading_number(text: &str) -> (String, String) {
    let t = text.trim();
    if let Some(rest) = t.strip_prefix("2^") {
        let end = rest.find(" - 1").expect("2^N - 1") + " - 1".len();
        return (
            format!("2^{}", &rest[..end]),
            rest[end..].trim().to_string(),
        );
    }
    let tokens: Vec<&str> = t.split(' ').collect();
    let is_number = |s: &str| s.parse::<f64>().is_ok();
    let is_group = |s: &str| s.len() == 3 && s.bytes().all(|b| b.is_ascii_digit());
    assert!(is_number(tokens[0]), "a number at the start of {text:?}");
    let mut n = 1;
    while n < tokens.len() && is_group(tokens[n]) {
        n += 1;
    }
    if n + 1 < tokens.len() && tokens[n] == "x" && is_number(tokens[n + 1]) {
        n += 2;
    }
    (tokens[..n].join(" "), tokens[n..].join(" "))
}

/// Whether `text` holds a digit: a cell that does must hold only numbers a test checks.
pub fn has_digit(text: &str) -> bool {
    text.bytes().any(|b| b.is_ascii_digit())
}

/// The backticked words of `text`, in order.
pub fn code_spans(text: &str) -> Vec<String> {
    text.split('`')
        .enumerate()
        .filter(|(i, _)| i % 2 == 1)
        .map(|(_, s)| s.to_string())
        .collect()
}
