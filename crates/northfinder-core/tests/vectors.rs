//! The shared test vectors (`vectors/` at the repository root, see its README): records with their truth and the
//! answers of an independent implementation. The CSVs and vectors.json are parsed here by hand.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use northfinder_core::sensor::MAGIC_SKEW;
use northfinder_core::{Config, Geometry, NorthFinder, Reference, Sample, SensorAxis, Site};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../vectors/");
const DEG: f64 = PI / 180.0;

// ---------------------------------------------------------------------------------------------
// A minimal JSON reader: objects, arrays, strings (no escapes beyond \" and \\), numbers, bools.
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Debug)]
enum Json {
    Null,
    Bool(bool),
    Num(f64),
    Str(String),
    Arr(Vec<Json>),
    Obj(BTreeMap<String, Json>),
}

impl Json {
    fn get(&self, key: &str) -> &Json {
        match self {
            Json::Obj(m) => m.get(key).unwrap_or_else(|| panic!("no key {key}")),
            _ => panic!("not an object looking up {key}"),
        }
    }
    fn num(&self, path: &str) -> f64 {
        let mut v = self;
        for k in path.split('.') {
            v = v.get(k);
        }
        match v {
            Json::Num(x) => *x,
            _ => panic!("{path} is not a number"),
        }
    }
    fn str(&self, key: &str) -> &str {
        match self.get(key) {
            Json::Str(s) => s,
            _ => panic!("{key} is not a string"),
        }
    }
    fn flag(&self, path: &str) -> bool {
        let mut v = self;
        for k in path.split('.') {
            v = v.get(k);
        }
        match v {
            Json::Bool(b) => *b,
            _ => panic!("{path} is not a bool"),
        }
    }
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn eat(&mut self, c: u8) {
        self.ws();
        assert_eq!(self.s[self.i], c, "expected '{}' at {}", c as char, self.i);
        self.i += 1;
    }
    fn peek(&mut self) -> u8 {
        self.ws();
        self.s[self.i]
    }
    fn string(&mut self) -> String {
        self.eat(b'"');
        let mut out = Vec::new();
        while self.s[self.i] != b'"' {
            if self.s[self.i] == b'\\' {
                self.i += 1;
            }
            out.push(self.s[self.i]);
            self.i += 1;
        }
        self.i += 1;
        String::from_utf8(out).unwrap()
    }
    fn value(&mut self) -> Json {
        match self.peek() {
            b'{' => {
                self.eat(b'{');
                let mut m = BTreeMap::new();
                if self.peek() == b'}' {
                    self.i += 1;
                    return Json::Obj(m);
                }
                loop {
                    let k = self.string();
                    self.eat(b':');
                    m.insert(k, self.value());
                    match self.peek() {
                        b',' => self.i += 1,
                        _ => {
                            self.eat(b'}');
                            return Json::Obj(m);
                        }
                    }
                }
            }
            b'[' => {
                self.eat(b'[');
                let mut v = Vec::new();
                if self.peek() == b']' {
                    self.i += 1;
                    return Json::Arr(v);
                }
                loop {
                    v.push(self.value());
                    match self.peek() {
                        b',' => self.i += 1,
                        _ => {
                            self.eat(b']');
                            return Json::Arr(v);
                        }
                    }
                }
            }
            b'"' => Json::Str(self.string()),
            b't' => self.word("true", Json::Bool(true)),
            b'f' => self.word("false", Json::Bool(false)),
            b'n' => self.word("null", Json::Null),
            _ => {
                let start = self.i;
                while self.i < self.s.len()
                    && matches!(
                        self.s[self.i],
                        b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E'
                    )
                {
                    self.i += 1;
                }
                let text = std::str::from_utf8(&self.s[start..self.i]).unwrap();
                Json::Num(text.parse().unwrap_or_else(|_| panic!("bad number {text}")))
            }
        }
    }
    fn word(&mut self, w: &str, v: Json) -> Json {
        assert!(self.s[self.i..].starts_with(w.as_bytes()));
        self.i += w.len();
        v
    }
}

fn vectors() -> Vec<Json> {
    let text = std::fs::read_to_string(format!("{DIR}vectors.json")).expect("vectors.json");
    let mut p = Parser {
        s: text.as_bytes(),
        i: 0,
    };
    match p.value() {
        Json::Arr(v) => v,
        _ => panic!("vectors.json is not an array"),
    }
}

/// A record CSV: a header naming the columns (any order), then rows of numbers.
fn record(name: &str) -> Vec<Sample> {
    let text = std::fs::read_to_string(format!("{DIR}{name}")).expect("record");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').map(str::trim).collect();
    let col = |n: &str| header.iter().position(|h| *h == n).expect(n);
    let (t, e, g, a) = (
        col("time_s"),
        col("encoder_rad"),
        col("gyro_rad_s"),
        col("accel_m_s2"),
    );
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            Sample {
                time: v[t],
                encoder: v[e],
                gyro: v[g],
                accel: v[a],
            }
        })
        .collect()
}

fn config(v: &Json, reference: Reference) -> Config {
    let site = Site {
        latitude: v.num("site.latitude_deg") * DEG,
        height: v.num("site.height_m"),
    };
    // The vectors were generated with β = arccos(1/√3) exactly.
    let axis = SensorAxis::skewed(MAGIC_SKEW);
    Config::new(
        site,
        Geometry {
            gyro: axis,
            accel: axis,
        },
        reference,
    )
    .unwrap()
}

/// |x| ≤ tol, and false for NaN.
fn within(x: f64, tol: f64) -> bool {
    x.abs() <= tol
}

fn wrap180(d: f64) -> f64 {
    let w = d.rem_euclid(360.0);
    if w > 180.0 {
        w - 360.0
    } else {
        w
    }
}

/// Sanity of the files themselves: every record parses, with the sample count its platform block
/// implies (rate × duration covering whole revolutions), and the truth is where the README says.
#[test]
fn vectors_parse() {
    let all = vectors();
    assert_eq!(all.len(), 3);
    for v in &all {
        let samples = record(v.str("record"));
        let n = (v.num("platform.sample_rate_hz") * v.num("platform.duration_s")).round();
        assert_eq!(samples.len() as f64, n, "{}", v.str("record"));
        if v.flag("platform.encoder_wrapped") {
            assert!(samples.iter().all(|s| (0.0..2.0 * PI).contains(&s.encoder)));
        }
    }
}

/// Noise-free records: the solution equals the truth to 1e-6° in azimuth, pitch and roll, for the
/// paper method (square reference) and the sine reference; whole revolutions as recorded.
#[test]
fn noise_free_records_match_truth() {
    let mut failures = Vec::new();
    for v in vectors()
        .iter()
        .filter(|v| v.num("noise.gyro_white_deg_h_per_sample") == 0.0)
    {
        let name = v.str("record");
        for (reference, key) in [(Reference::Square, "paper"), (Reference::Sine, "sine")] {
            let sol = NorthFinder::run(config(v, reference), record(name)).unwrap();
            let a = &sol.attitude;
            let errors = [
                wrap180(a.azimuth / DEG - v.num("truth.azimuth_deg")),
                a.pitch / DEG - v.num("truth.pitch_deg"),
                a.roll / DEG - v.num("truth.roll_deg"),
            ];
            let revs = v.num(&format!("expected.{key}.revolutions"));
            println!("{name} {reference:?}: errors az/pitch/roll {errors:?}°");
            if errors.iter().any(|&e| !within(e, 1e-6))
                || f64::from(sol.demodulation.revolutions) != revs
            {
                failures.push(format!(
                    "{name} {reference:?}: errors az/pitch/roll {errors:?}°, revolutions {} \
                     (expected {revs})",
                    sol.demodulation.revolutions
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Noise-free records: the gyro drift (0.01 °/h) and accelerometer bias (100 µg) the records were
/// made with (`truth`), to 1e-9 of their size (the independent implementation's sine answer is
/// within 7e-14 °/h and 8e-11 µg of them).
#[test]
fn noise_free_records_drift_and_bias() {
    let mut failures = Vec::new();
    for v in vectors()
        .iter()
        .filter(|v| v.num("noise.gyro_white_deg_h_per_sample") == 0.0)
    {
        let name = v.str("record");
        for reference in [Reference::Square, Reference::Sine] {
            let sol = NorthFinder::run(config(v, reference), record(name)).unwrap();
            let drift = sol.gyro_drift / (DEG / 3600.0);
            let bias = sol.accel_bias / 9.806_65e-6;
            let (eg, ea) = (
                drift - v.num("truth.gyro_bias_deg_h"),
                bias - v.num("truth.accel_bias_ug"),
            );
            println!("{name} {reference:?}: drift error {eg:.3e} °/h, bias error {ea:.3e} µg");
            if !(within(eg, 1e-11) && within(ea, 1e-7)) {
                failures.push(format!(
                    "{name} {reference:?}: drift error {eg:.3e} °/h, bias error {ea:.3e} µg"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The noisy record: the square-reference azimuth within 0.005′ of `expected.paper` (README: a
/// correct implementation agrees to about 0.001′) and the sine one within 0.001′ of
/// `expected.sine`.
#[test]
fn noisy_record_matches_independent_implementation() {
    let all = vectors();
    let v = all
        .iter()
        .find(|v| v.num("noise.gyro_white_deg_h_per_sample") > 0.0)
        .expect("a noisy record");
    let name = v.str("record");
    for (reference, key, tol_arcmin) in [
        (Reference::Square, "paper", 0.005),
        (Reference::Sine, "sine", 0.001),
    ] {
        let sol = NorthFinder::run(config(v, reference), record(name)).unwrap();
        let want = v.num(&format!("expected.{key}.azimuth_deg"));
        let diff = wrap180(sol.attitude.azimuth / DEG - want) * 60.0;
        println!("{name} {reference:?}: azimuth − expected.{key} = {diff:.6}′");
        assert!(
            diff.abs() <= tol_arcmin,
            "{name} {reference:?}: azimuth {} vs expected {want}: {diff:.5}′ > {tol_arcmin}′",
            sol.attitude.azimuth / DEG
        );
        // Pitch and roll see the same accelerometer samples: they agree to well under an arcsecond.
        for (got, what) in [(sol.attitude.pitch, "pitch"), (sol.attitude.roll, "roll")] {
            let d = (got / DEG - v.num(&format!("expected.{key}.{what}_deg"))) * 3600.0;
            assert!(d.abs() <= 0.1, "{name} {reference:?} {what}: {d}″");
        }
        assert_eq!(
            f64::from(sol.demodulation.revolutions),
            v.num(&format!("expected.{key}.revolutions"))
        );
    }
}
