//! [`Scenario::check`]: every numeric key within its range (from [`keys::KEYS`]), then the rules
//! between keys ([`keys::RULES`]).

use super::keys::{KEYS, RULES};
use super::{Scenario, ScenarioError};

impl Scenario {
    /// Checks every value's range, then the rules between keys; `file` names the scenario in
    /// messages. The first value out of range is refused, naming its key (a list entry's as
    /// `base.motion.0.frequency_hz`) and the rule it breaks.
    pub fn check(&self, file: &str) -> Result<(), ScenarioError> {
        let fail = |key: String, value: f64, rule: &'static str| ScenarioError::OutOfRange {
            file: file.to_owned(),
            key,
            value,
            rule,
        };
        for key in KEYS {
            let Some(range) = &key.range else { continue };
            for entry in 0..key.entries(self) {
                match key.number(self, entry) {
                    Some(value) if !range.contains(value) => {
                        return Err(fail(key.spelled(entry), value, range.rule))
                    }
                    _ => {}
                }
            }
        }
        for rule in RULES {
            // A rule on a list entry's key holds for each entry.
            let row = KEYS.iter().find(|k| k.path == rule.key);
            for entry in 0..row.map_or(1, |k| k.entries(self)) {
                if !(rule.holds)(self, entry) {
                    let key = row.map_or(rule.key.to_owned(), |k| k.spelled(entry));
                    return Err(fail(key, (rule.value)(self, entry), rule.rule));
                }
            }
        }
        Ok(())
    }
}
