//! The key table (`northfinder_sim::scenario::keys`) against the scenario's structs and serde:
//! every field is a row and every row a field, the defaults and required keys are the structs',
//! the words are serde's, and every range refuses what it leaves out, naming the key.

use std::collections::BTreeSet;

use northfinder_sim::scenario::keys::{self, Kind, Value, Zero, KEYS};
use northfinder_sim::scenario::ScenarioError;
use northfinder_sim::Scenario;

mod common;

/// An index table, for its keys.
const INDEX: &str = "platform.index={positions=4,dwell_s=15.0,move_s=3.0}";

/// A random sway term and a random vibration band, for their keys.
const RANDOM: [&str; 3] = [
    INDEX,
    "base.sway=[{axis=\"roll\",rms_arcsec=2.0,frequency_hz=0.6,damping=0.1}]",
    "base.vibration=[{axis=\"yaw\",rms_arcsec=0.5,low_hz=10.0,high_hz=30.0}]",
];

/// Every required key, with an index table, one motion term, one random sway term and one
/// random vibration band.
const REQUIRED: &str = "[site]\nlatitude_deg = 45.0\n\
    [vehicle]\nazimuth_deg = 10.0\npitch_deg = 0.0\nroll_deg = 0.0\n\
    [platform]\nrate_deg_s = 5.0\n\
    [platform.index]\npositions = 4\ndwell_s = 15.0\nmove_s = 3.0\n\
    [sampling]\nrate_hz = 100.0\nduration_s = 72.0\n\
    [[base.motion]]\naxis = \"pitch\"\namplitude_arcsec = 2.0\nfrequency_hz = 0.5\n\
    [[base.sway]]\naxis = \"roll\"\nrms_arcsec = 2.0\nfrequency_hz = 0.6\ndamping = 0.1\n\
    [[base.vibration]]\naxis = \"yaw\"\nrms_arcsec = 0.5\nlow_hz = 10.0\nhigh_hz = 30.0\n";

/// The dotted paths of every value in a TOML table, a list entry's index as `N`.
fn paths(table: &toml::Table, prefix: &str, out: &mut BTreeSet<String>) {
    for (name, value) in table {
        let path = format!("{prefix}{name}");
        match value {
            toml::Value::Table(t) => paths(t, &format!("{path}."), out),
            toml::Value::Array(entries) if entries.iter().all(toml::Value::is_table) => {
                for e in entries {
                    paths(e.as_table().unwrap(), &format!("{path}.N."), out);
                }
            }
            _ => {
                out.insert(path);
            }
        }
    }
}

#[test]
fn every_field_is_a_key_and_every_key_a_field() {
    let s = Scenario::from_toml(REQUIRED, "required.toml").unwrap();
    let mut fields = BTreeSet::new();
    paths(
        &toml::from_str::<toml::Table>(&s.to_toml()).unwrap(),
        "",
        &mut fields,
    );
    let rows: BTreeSet<String> = KEYS.iter().map(|k| k.path.to_owned()).collect();
    assert_eq!(
        fields, rows,
        "the struct fields and the table's rows differ"
    );
    assert_eq!(rows.len(), KEYS.len(), "a key is listed twice");
}

#[test]
fn defaults_and_required_keys_are_the_structs() {
    let s = Scenario::from_toml(REQUIRED, "required.toml").unwrap();
    for key in KEYS {
        let line = format!("\n{} = ", key.name());
        match key.default {
            Some(default) => assert_eq!(key.get(&s, 0), Some(default), "{}", key.path),
            None => {
                // Leaving it out is refused, naming it.
                let at = REQUIRED
                    .find(&format!("[{}]", key.table().trim_end_matches(".N")))
                    .unwrap();
                let start = at + REQUIRED[at..].find(&line).unwrap();
                let end = start + 1 + REQUIRED[start + 1..].find('\n').unwrap();
                let text = format!("{}{}", &REQUIRED[..start], &REQUIRED[end..]);
                let e = Scenario::from_toml(&text, "r.toml").unwrap_err();
                assert!(
                    matches!(e, ScenarioError::Parse { .. }) && e.to_string().contains(key.name()),
                    "{}: {e}",
                    key.path
                );
            }
        }
    }
}

#[test]
fn every_key_is_found_by_its_spelling_and_reads_back_what_it_sets() {
    let mut s = common::scenario("navigation-grade", &RANDOM);
    for key in KEYS {
        let entry = key.entries(&s) - 1;
        assert_eq!(
            keys::find(&key.spelled(entry)).map(|(k, e)| (k.path, e)),
            Some((key.path, entry))
        );
        let value = key.get(&s, entry).unwrap_or_else(|| panic!("{}", key.path));
        assert!(key.set(&mut s, entry, value), "{}", key.path);
        assert_eq!(key.get(&s, entry), Some(value));
        // A value of another kind is not set.
        let other = match key.kind() {
            Kind::Flag => Value::Number(1.0),
            _ => Value::Flag(true),
        };
        assert!(!key.set(&mut s, entry, other), "{}", key.path);
        assert_eq!(key.group().name(), key.path.split('.').next().unwrap());
    }
    assert!(keys::find("base.motion.x.frequency_hz").is_none());
    assert!(keys::find("base.motion.frequency_hz").is_none());
    assert!(keys::find("gyro.no_such_key").is_none());
}

/// A word set through the table is the word serde reads from the file.
#[test]
fn words_are_the_files() {
    for key in KEYS {
        let Kind::Word(words) = key.kind() else {
            continue;
        };
        let base = Scenario::from_toml(REQUIRED, "w.toml").unwrap();
        for word in words {
            let set = format!("{}=\"{word}\"", key.spelled(0));
            let read = Scenario::from_toml_with(REQUIRED, "w.toml", &[set]).unwrap();
            let mut through_table = base.clone();
            assert!(key.set(&mut through_table, 0, Value::Word(word)));
            assert_eq!(through_table, read, "{}: {word}", key.path);
            assert_eq!(key.get(&read, 0), Some(Value::Word(word)));
        }
        let mut s = base.clone();
        assert!(!key.set(&mut s, 0, Value::Word("sideways")));
        assert_eq!(s, base);
    }
}

/// Values just outside each range (and the non-finite ones) are refused, naming the key (a list
/// entry's by its index) and the range's rule; the ends inside are accepted by the range.
#[test]
fn every_range_refuses_what_it_leaves_out() {
    let base = common::scenario("navigation-grade", &RANDOM);
    base.check("nav").unwrap();
    for key in KEYS {
        let Some(range) = key.range else { continue };
        let entry = key.entries(&base) - 1;
        let step = |x: f64| match key.kind() {
            Kind::Whole => 1.0,
            _ => 1e-6 * x.abs().max(1.0),
        };
        let mut outside = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        outside.push(if range.lo_in {
            range.lo - step(range.lo)
        } else {
            range.lo
        });
        if range.hi.is_finite() {
            outside.push(if range.hi_in {
                range.hi + step(range.hi)
            } else {
                range.hi
            });
        }
        if range.zero == Zero::Refused {
            outside.push(0.0);
        }
        for x in outside {
            assert!(!range.contains(x), "{}: {x}", key.path);
            let value = match key.kind() {
                Kind::Whole if !(0.0..=f64::from(u32::MAX)).contains(&x) => continue,
                Kind::Whole => Value::Whole(x as u32),
                _ => Value::Number(x),
            };
            let mut s = base.clone();
            assert!(key.set(&mut s, entry, value));
            match s.check("r.toml") {
                Err(ScenarioError::OutOfRange {
                    key: named, rule, ..
                }) => {
                    assert_eq!(named, key.spelled(entry));
                    assert_eq!(rule, range.rule, "{}", key.path);
                }
                other => panic!("{} = {x}: {other:?}", key.path),
            }
        }
        for x in [range.lo, range.hi] {
            let inside = match x {
                x if x == range.lo && range.lo_in => x,
                x if x == range.hi && range.hi_in && x.is_finite() => x,
                _ => continue,
            };
            assert!(range.contains(inside), "{}: {inside}", key.path);
        }
        if range.zero == Zero::Allowed {
            assert!(range.contains(0.0));
        }
    }
}

#[test]
fn errors_off_keeps_the_instrument_and_resets_each_error() {
    let nav = common::scenario("navigation-grade", &[]);
    let mut off = nav.clone();
    keys::errors_off(&mut off);
    assert!(off.base.motion.is_empty());
    for key in KEYS.iter().filter(|k| k.list().is_none()) {
        let expected = if key.error {
            key.default
        } else {
            key.get(&nav, 0)
        };
        assert_eq!(key.get(&off, 0), expected, "{}", key.path);
    }
    off.check("off").unwrap();
}
