//! The scenario section: every key of the scenario, part by part, in data-sheet units.

use northfinder_sim::scenario::keys::{Group, Key, Value, KEYS, LISTS};
use northfinder_sim::Scenario;

use super::page::{esc, fmt_value, Page};

/// One scenario parameter: where it is, its name, its value and unit, whether it is the default.
struct Param {
    key: String,
    name: String,
    value: String,
    unit: &'static str,
    default: bool,
}

/// A value as the page shows it: numbers as a data sheet prints them, words unquoted.
fn value_text(v: Value) -> String {
    match v {
        Value::Number(x) => fmt_value(x),
        Value::Whole(n) => n.to_string(),
        Value::Flag(b) => b.to_string(),
        Value::Word(w) => w.to_owned(),
    }
}

/// The scenario's parameters, part by part, each key of the key table the scenario has (a
/// `[[base.motion]]` term's keys term by term) with its label, data-sheet unit and whether it is
/// at its default.
fn parameters(scenario: &Scenario) -> Vec<(Group, Vec<Param>)> {
    let param = |key: &Key, entry: usize, name: String| {
        key.get(scenario, entry).map(|value| Param {
            key: key.spelled(entry),
            name,
            value: value_text(value),
            unit: key.unit,
            default: key.default == Some(value),
        })
    };
    let mut groups = Vec::new();
    for group in Group::ALL {
        let mut params: Vec<Param> = Vec::new();
        for key in KEYS
            .iter()
            .filter(|k| k.group() == group && k.list().is_none())
        {
            // A key of a table inside the part's (`platform.index`) is named after it.
            let name = match key.table().split_once('.') {
                Some((_, inner)) => format!("{}: {}", inner.replace('.', " "), key.label),
                None => key.label.to_owned(),
            };
            params.extend(param(key, 0, name));
        }
        for list in LISTS
            .iter()
            .filter(|l| l.path.split('.').next() == Some(group.name()))
        {
            if list.is_empty(scenario) {
                params.push(Param {
                    key: list.path.to_owned(),
                    name: list.label.to_owned(),
                    value: list.empty.to_owned(),
                    unit: "",
                    default: true,
                });
            }
            for entry in 0..list.len(scenario) {
                for key in list.keys() {
                    let name = format!("{} {entry}: {}", list.entry, key.label);
                    params.extend(param(key, entry, name));
                }
            }
        }
        if !params.is_empty() {
            groups.push((group, params));
        }
    }
    groups
}

impl Page<'_> {
    pub(super) fn scenario_section(&self, out: &mut String) {
        outln!(out, "<h2 id=\"scenario\">Scenario</h2>");
        outln!(
            out,
            "<p class=\"how\">How to read this: every key of the scenario, after the overrides, \
             in the units of the parts' data sheets; grey rows are at their defaults (the error \
             is off). The last column is the key as <code>--set</code> and \
             <code>sweep --param</code> spell it (a <code>[[base.motion]]</code> term by its index, \
             from 0 in the file's order).</p>"
        );
        outln!(out, "<div class=\"parts\">");
        for (group, params) in parameters(self.scenario) {
            outln!(out, "<div>\n<h3>{}</h3>", esc(group.title()));
            outln!(
                out,
                "<table>\n<tr><th>parameter</th><th class=\"n\">value</th><th>unit</th>\
                 <th>key</th></tr>"
            );
            for p in params {
                outln!(
                    out,
                    "<tr{}><td>{}</td><td class=\"n\">{}</td><td>{}</td><td class=\"k\">{}</td></tr>",
                    if p.default { " class=\"default\"" } else { "" },
                    esc(&p.name),
                    esc(&p.value),
                    esc(p.unit),
                    esc(&p.key)
                );
            }
            outln!(out, "</table>\n</div>");
        }
        outln!(out, "</div>");
    }
}
