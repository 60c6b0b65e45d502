//! `scenarios/README.md`'s key table is generated from the key table
//! (`northfinder_sim::scenario::keys`): this test fails when the committed file is out of date,
//! and with `NORTHFINDER_BLESS=1` rewrites the generated part instead
//! (`NORTHFINDER_BLESS=1 cargo test -p northfinder-sim --test readme`).

use std::path::PathBuf;

use northfinder_sim::scenario::keys::{Key, Range, Value, Zero, KEYS, RULES};

const BEGIN: &str =
    "<!-- keys: begin (generated from crates/northfinder-sim/src/scenario/keys.rs) -->";
const END: &str = "<!-- keys: end -->";

fn readme() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/README.md"
    ))
}

/// A number as the README writes it: `−` for minus, whole numbers of five digits and more in
/// groups of three, powers of ten from 10⁶ as such, others to 9 significant digits.
fn number(x: f64) -> String {
    let sign = if x < 0.0 { "−" } else { "" };
    let a = x.abs();
    if a.fract() == 0.0 && a < 1e15 {
        let exponent = a.log10().round();
        if a >= 1e6 && 10f64.powf(exponent) == a {
            let superscript: String = (exponent as u32)
                .to_string()
                .chars()
                .map(|d| "⁰¹²³⁴⁵⁶⁷⁸⁹".chars().nth(d as usize - '0' as usize).unwrap())
                .collect();
            return format!("{sign}10{superscript}");
        }
        let digits = (a as u64).to_string();
        if digits.len() < 5 {
            return format!("{sign}{digits}");
        }
        let mut grouped = String::new();
        for (i, d) in digits.chars().enumerate() {
            if i > 0 && (digits.len() - i).is_multiple_of(3) {
                grouped.push(' ');
            }
            grouped.push(d);
        }
        return format!("{sign}{grouped}");
    }
    let text = format!("{a}");
    let text = if text.len() > 10 {
        let decimals = (8 - a.log10().floor() as i32).max(0) as usize;
        format!("{a:.decimals$}")
    } else {
        text
    };
    format!("{sign}{text}")
}

fn range(r: &Range) -> String {
    let interval = if r.hi.is_infinite() {
        format!("{} {}", if r.lo_in { "≥" } else { ">" }, number(r.lo))
    } else {
        format!(
            "{}{}, {}{}",
            if r.lo_in { "[" } else { "(" },
            number(r.lo),
            number(r.hi),
            if r.hi_in { "]" } else { ")" }
        )
    };
    match r.zero {
        Zero::AsInterval => interval,
        Zero::Allowed => format!("0 or {interval}"),
        Zero::Refused => format!("{interval}, not 0"),
    }
}

fn value(v: &Value) -> String {
    match v {
        Value::Number(x) => number(*x),
        Value::Whole(n) => n.to_string(),
        Value::Flag(b) => format!("`{b}`"),
        Value::Word(w) => format!("`\"{w}\"`"),
    }
}

fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

fn row(key: &Key, first_of_table: bool) -> String {
    let table = if !first_of_table {
        String::new()
    } else if let Some(list) = key.list() {
        format!("`[[{}]]`", list.path)
    } else {
        format!("`[{}]`", key.table())
    };
    let range = match (&key.range, key.kind()) {
        (Some(r), _) => range(r),
        (None, northfinder_sim::scenario::keys::Kind::Word(words)) => words
            .iter()
            .map(|w| format!("`\"{w}\"`"))
            .collect::<Vec<_>>()
            .join(", "),
        (None, _) => "`true`, `false`".to_owned(),
    };
    format!(
        "| {table} | `{}` | {} | {} | {} | {} | {} |\n",
        key.name(),
        if key.unit.is_empty() { "—" } else { key.unit },
        key.default.as_ref().map_or("required".to_owned(), value),
        cell(&range),
        cell(key.doc),
        if key.module.is_empty() {
            String::new()
        } else {
            format!("`{}`", key.module)
        }
    )
}

/// The generated part of the README: the key table, then the rules between keys.
fn generated() -> String {
    let mut out = String::from(
        "| table | key | unit | default | range | meaning | module |\n\
         |---|---|---|---|---|---|---|\n",
    );
    let mut table = "";
    for key in KEYS {
        out += &row(key, key.table() != table);
        table = key.table();
    }
    out += "\nBetween keys, once each is in its range:\n\n";
    for rule in RULES {
        out += &format!("- `{}`: {}\n", rule.key, rule.rule);
    }
    out
}

#[test]
fn readme_key_table_is_up_to_date() {
    let path = readme();
    let text = std::fs::read_to_string(&path).expect("scenarios/README.md reads");
    let (Some(begin), Some(end)) = (text.find(BEGIN), text.find(END)) else {
        panic!("scenarios/README.md has no `{BEGIN}` … `{END}` markers");
    };
    let start = begin + BEGIN.len() + 1;
    let committed = &text[start..end];
    let fresh = format!("{}\n", generated());
    if committed == fresh {
        return;
    }
    if std::env::var_os("NORTHFINDER_BLESS").is_some() {
        let updated = format!("{}{fresh}{}", &text[..start], &text[end..]);
        std::fs::write(&path, updated).expect("scenarios/README.md writes");
        return;
    }
    panic!(
        "scenarios/README.md's key table is out of date with the key table \
         (crates/northfinder-sim/src/scenario/keys.rs): rewrite it with\n\
         NORTHFINDER_BLESS=1 cargo test -p northfinder-sim --test readme\n\
         --- committed ---\n{committed}--- generated ---\n{fresh}"
    );
}

#[test]
fn numbers_are_written_as_the_readme_writes_them() {
    assert_eq!(number(-89.0), "−89");
    assert_eq!(number(20_000.0), "20 000");
    assert_eq!(number(100_000.0), "100 000");
    assert_eq!(number(3600.0), "3600");
    assert_eq!(number(1e6), "10⁶");
    assert_eq!(number(-1e7), "−10⁷");
    assert_eq!(number(0.1), "0.1");
    assert_eq!(number(54.735_610_317_245_35), "54.7356103");
}
