//! Never a confident wrong answer: records as real loggers make them, and as people mislabel
//! them, solved as a user solves them (`northfinder_solve::solve`, the record read back from its
//! CSV). Every answer must be refused with the reason, or stand with a warning that names the
//! problem, or be right within a few of its own σ.
//!
//! - The table: each case of the field's usual mistakes, with what must happen.
//! - The fuzz: random mutations of simulated records (gaps, scaled and flipped columns, outliers,
//!   byte damage, swapped columns); the count of answers more than 4σ + 0.5′ from the truth
//!   without any warning must be zero. `PROPTEST_CASES` sets how many records (64 by default
//!   here, in CI time; the closing measurement ran 10⁴). A wrong latitude is not among the
//!   mutations: its size shows in the Earth-rate ratio (the table's case); its sign (the
//!   vertical Earth rate it flips is one with the gyro's unknown drift in the gyro's mean) shows
//!   only through the tilt: the heading's tilt correction then takes the vertical rate with the
//!   wrong sign, which turns the heading by about 2·tan φ·tilt and the Earth-rate ratio by as
//!   much. On a tilted base that is warned of with every heading the record fits (the table's
//!   cases, and a mirror image of the record, which is the other hemisphere's); on a level one
//!   no record alone can tell.

use northfinder_core::angle::wrap_pi;
use northfinder_core::units::{ARCMIN, ARCSEC, DEG};
use northfinder_sim::simulate::Simulator;
use northfinder_sim::Scenario;
use northfinder_solve::{Method, Pairing, Record, Setup, Solved};

mod common;

/// The paper scenario's record of `seed`, `duration` s long, as CSV text.
fn csv_of(seed: u64, duration: f64) -> String {
    csv_with(seed, &[&format!("sampling.duration_s={duration}")])
}

/// The paper scenario's record of `seed` with `sets`, as CSV text.
fn csv_with(seed: u64, sets: &[&str]) -> String {
    let sc = common::paper(sets);
    let mut bytes = Vec::new();
    Simulator::new(&sc).record(seed).write(&mut bytes).unwrap();
    String::from_utf8(bytes).unwrap()
}

fn scenario() -> Scenario {
    common::paper(&[])
}

/// Solves CSV text as `northfinder solve` does, at latitude `latitude_deg`.
fn solve(text: &str, latitude_deg: f64, method: Method) -> Result<Solved, String> {
    let sc = scenario();
    let record = Record::read(text.as_bytes(), "fuzz.csv").map_err(|e| e.to_string())?;
    let mut site = sc.site();
    site.latitude = latitude_deg * DEG;
    let setup = Setup::new(site, sc.geometry()).map_err(|e| e.to_string())?;
    northfinder_solve::solve(&record, "fuzz.csv", &setup, method, Pairing::All)
        .map_err(|e| e.to_string())
}

/// The azimuth error, arcmin.
fn azimuth_error(s: &Solved) -> f64 {
    wrap_pi(s.solution.attitude.azimuth - scenario().truth().attitude.azimuth) / ARCMIN
}

/// Each row's columns edited by `edit` (time, encoder, gyro, accelerometer as numbers).
fn edit_rows(text: &str, mut edit: impl FnMut(usize, &mut [f64; 4])) -> String {
    let mut out = String::new();
    for (k, line) in text.lines().enumerate() {
        if k == 0 {
            out.push_str(line);
        } else {
            let mut v = [0.0; 4];
            for (slot, f) in v.iter_mut().zip(line.split(',')) {
                *slot = f.parse().unwrap();
            }
            edit(k - 1, &mut v);
            out.push_str(&format!("{},{},{},{}", v[0], v[1], v[2], v[3]));
        }
        out.push('\n');
    }
    out
}

/// The paper record `text` with its platform stalled for `rows` rows from row `from`: the
/// encoder held at that row's reading, the gyro without the spin it read (cos β·5 °/s), the
/// accelerometer held too; the rows after them those `rows` rows earlier, at their own times
/// (the turn resumed where it stopped).
fn stalled(text: &str, from: usize, rows: usize) -> String {
    let spin = 54.7356f64.to_radians().cos() * 5f64.to_radians();
    let lines: Vec<&str> = text.lines().collect();
    let row = |k: usize| -> Vec<f64> {
        lines[k + 1]
            .split(',')
            .map(|f| f.parse().unwrap())
            .collect()
    };
    let mut out = format!("{}\n", lines[0]);
    for k in 0..lines.len() - 1 {
        let v = if k < from {
            row(k)
        } else if k < from + rows {
            let (held, now) = (row(from), row(k));
            vec![now[0], held[1], now[2] - spin, held[3]]
        } else {
            let mut earlier = row(k - rows);
            earlier[0] = row(k)[0];
            earlier
        };
        out.push_str(&format!("{},{},{},{}\n", v[0], v[1], v[2], v[3]));
    }
    out
}

/// A spread of row k's, uniform in [−1, 1), independent from row to row (k through
/// SplitMix64's finaliser: a clock's scatter).
fn spread(k: usize) -> f64 {
    let mut z = (k as u64)
        .wrapping_add(1)
        .wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    2.0 * (z >> 11) as f64 / (1u64 << 53) as f64 - 1.0
}

/// The header and the rows (0-based data rows) that `keep` keeps.
fn kept_rows(text: &str, keep: impl Fn(usize) -> bool) -> String {
    text.lines()
        .enumerate()
        .filter(|&(k, _)| k == 0 || keep(k - 1))
        .map(|(_, l)| format!("{l}\n"))
        .collect()
}

/// The rows `from..to` (0-based data rows) left out.
fn without_rows(text: &str, from: usize, to: usize) -> String {
    kept_rows(text, |k| !(from..to).contains(&k))
}

/// What a case must give.
enum Expect {
    /// Refused, the message holding every needle.
    Refused(&'static [&'static str]),
    /// Answered within 3 of its own σ, with a warning holding every needle (none: no warning
    /// needed).
    Answered(&'static [&'static str]),
    /// Answered, maybe off, but with a warning holding every needle.
    Warned(&'static [&'static str]),
}

#[test]
#[allow(clippy::approx_constant)] // π rounded on purpose, as a logger may write it
fn the_fields_usual_mistakes() {
    let one = csv_of(42, 72.0);
    let four = csv_of(42, 288.0);
    let g = 9.80665;
    let cases: Vec<(&str, String, f64, Expect)> = vec![
        (
            "2-s gap",
            without_rows(&one, 3000, 3200),
            30.0,
            Expect::Answered(&["gaps: 1", "longest 2.000 s"]),
        ),
        (
            "5-s gap",
            without_rows(&one, 3000, 3500),
            30.0,
            Expect::Answered(&["gaps: 1", "longest 5.000 s"]),
        ),
        (
            "8-s gap",
            without_rows(&one, 3000, 3800),
            30.0,
            Expect::Answered(&["gaps: 1", "longest 8.000 s"]),
        ),
        (
            "a 76-s gap (the platform turned a revolution and 20° unseen, which its encoder shows as 20°)",
            without_rows(&four, 10_000, 17_600),
            30.0,
            Expect::Refused(&["rows missing: the platform turned 380.0", "in the 76.010 s"]),
        ),
        (
            "a logger going from 100 Hz to 50 Hz after two of four revolutions",
            kept_rows(&four, |k| k < 14_400 || k % 2 == 0),
            30.0,
            Expect::Answered(&[
                "sampling: from line 14403 on, the rows are 20.000 ms apart, not 10.000 ms",
                "or it keeps one row in 2 from there",
            ]),
        ),
        (
            "a logger going from 50 Hz to 100 Hz after one of four revolutions",
            kept_rows(&four, |k| k >= 7200 || k % 2 == 0),
            30.0,
            Expect::Answered(&["sampling: from line 3603 on, the rows are 10.000 ms apart"]),
        ),
        (
            "a logger stopped in the middle of its last line",
            // The last row's accelerometer value and the line feed gone.
            four.trim_end().rsplit_once(',').unwrap().0.to_owned(),
            30.0,
            Expect::Answered(&["last line: line 28801", "cut short", "the row was left out"]),
        ),
        (
            "the platform stalling for 0.2 s",
            stalled(&four, 10_000, 20),
            30.0,
            Expect::Answered(&["turn: the encoder's angle strays", "a stall"]),
        ),
        (
            "the platform stalling for 1 s",
            stalled(&four, 10_000, 100),
            30.0,
            Expect::Refused(&["the platform's turn was not steady", "strays"]),
        ),
        (
            "two records one after the other, 228 s apart",
            {
                let later = edit_rows(&one, |_, v| v[0] += 300.0);
                format!("{one}{}", later.split_once('\n').unwrap().1)
            },
            30.0,
            Expect::Refused(&["rows missing", "in the 228.010 s since the previous row"]),
        ),
        (
            "the gyro's cumulative angle under `gyro_rad_s`",
            {
                let mut angle = 0.0;
                edit_rows(&one, |_, v| {
                    angle += v[2] * 0.01;
                    v[2] = angle;
                })
            },
            30.0,
            Expect::Refused(&["it holds the cumulative angle", "gyro_dtheta_rad"]),
        ),
        (
            "accelerometer with gravity taken out (an IMU's linear acceleration)",
            {
                let mut sum = 0.0;
                edit_rows(&one, |_, v| sum += v[3]);
                edit_rows(&one, |_, v| v[3] -= sum / 7200.0)
            },
            30.0,
            Expect::Refused(&["gravity taken out", "linear acceleration"]),
        ),
        (
            "accelerometer in g",
            edit_rows(&one, |_, v| v[3] /= g),
            30.0,
            Expect::Refused(&["accelerometer is in g"]),
        ),
        (
            "accelerometer in mg (its tilt's signal 102 × too: the core refused the tilt first)",
            edit_rows(&one, |_, v| v[3] /= g * 1e-3),
            30.0,
            Expect::Refused(&["accelerometer is in mg", "multiply its column by 0.00980665"]),
        ),
        (
            "accelerometer in a converter's codes of 1 µg",
            edit_rows(&one, |_, v| v[3] = (v[3] / (g * 1e-6)).round()),
            30.0,
            Expect::Refused(&["a converter's codes", "implies 1.00", "µg a code"]),
        ),
        (
            "gyro sign flipped",
            edit_rows(&one, |_, v| v[2] = -v[2]),
            30.0,
            Expect::Refused(&["sign is flipped"]),
        ),
        (
            "increments under gyro_rad_s",
            edit_rows(&one, |_, v| v[2] *= 0.01),
            30.0,
            Expect::Refused(&["angle increments, not rates", "gyro_dtheta_rad"]),
        ),
        (
            "encoder in degrees",
            edit_rows(&one, |_, v| v[1] = v[1].to_degrees()),
            30.0,
            Expect::Refused(&["encoder is in degrees"]),
        ),
        (
            "encoder in degrees, wrapped at 360 (it falls by 359.95 at the first wrap, 72 s in)",
            edit_rows(&four, |_, v| v[1] = v[1].to_degrees().rem_euclid(360.0)),
            30.0,
            Expect::Refused(&["jumped by -359.95", "degrees", "multiply it by π/180"]),
        ),
        (
            "gyro rates as a pulse counter's counts a second (1.6″ pulses: 6500 a second)",
            edit_rows(&one, |_, v| v[2] = (v[2] / (1.6 * ARCSEC)).round()),
            30.0,
            Expect::Refused(&["a pulse counter's counts", "implies 1.59", "″ a pulse"]),
        ),
        (
            "encoder in a 22-bit encoder's counts (582 a row at 5 °/s and 100 Hz)",
            edit_rows(&one, |_, v| {
                v[1] = (v[1] / std::f64::consts::TAU * 4_194_304.0).round()
            }),
            30.0,
            Expect::Refused(&["more than a whole turn", "counts in a revolution"]),
        ),
        (
            "times from a computer's clock stamping the rows as they arrive (±3 ms at 100 Hz)",
            edit_rows(&four, |k, v| v[0] += 3e-3 * spread(k)),
            30.0,
            Expect::Refused(&["the time column's intervals scatter by 2", "sampler's own times"]),
        ),
        (
            "times stamped ±0.1 ms off the sampler's (the intervals' scatter 0.8%)",
            edit_rows(&four, |k, v| v[0] += 1e-4 * spread(k)),
            30.0,
            Expect::Answered(&["timing: the time column's intervals scatter by 0.8%"]),
        ),
        (
            "a row written twice (a logger's serial buffer)",
            {
                let lines: Vec<&str> = one.lines().collect();
                let mut twice = lines[..3001].join("\n");
                twice.push('\n');
                twice.push_str(&lines[3000..].join("\n"));
                twice.push('\n');
                twice
            },
            30.0,
            Expect::Answered(&["duplicates: 1 row(s) repeated the row before them"]),
        ),
        (
            "the encoder read as 0 in one row (a read-out's dropout: a 150° step and back)",
            edit_rows(&one, |k, v| {
                if k == 3000 {
                    v[1] = 0.0
                }
            }),
            30.0,
            Expect::Answered(&["encoder: 1 reading(s) off the platform's turn", "line 3002"]),
        ),
        (
            "the encoder read as 0 in two rows in a row, and 0.01 rad off in another",
            edit_rows(&four, |k, v| match k {
                10_000 | 10_001 => v[1] = 0.0,
                20_000 => v[1] += 0.01,
                _ => {}
            }),
            30.0,
            Expect::Answered(&["encoder: 3 reading(s) off the platform's turn", "worst at line 1000"]),
        ),
        (
            "the gyro read as 0 for 20 rows (a sensor's dropout)",
            edit_rows(&one, |k, v| {
                if (3000..3020).contains(&k) {
                    v[2] = 0.0
                }
            }),
            30.0,
            Expect::Answered(&["stuck: 20 row(s) in 1 run(s)", "line 3002, the gyro, reading 0"]),
        ),
        (
            "the accelerometer read as -9999 (a logger's fill value) for 5 rows, twice",
            edit_rows(&four, |k, v| {
                if (1000..1005).contains(&k) || (9000..9005).contains(&k) {
                    v[3] = -9999.0
                }
            }),
            30.0,
            Expect::Answered(&["stuck: 10 row(s) in 2 run(s)", "the accelerometer, reading -9999"]),
        ),
        (
            "an increment gyro read as 0 for 200 rows (2 s)",
            edit_rows(&csv_with(42, &["gyro.output=\"increments\""]), |k, v| {
                if (3000..3200).contains(&k) {
                    v[2] = 0.0
                }
            }),
            30.0,
            Expect::Answered(&["stuck: 200 row(s) in 1 run(s)"]),
        ),
        (
            "encoder in turns, one revolution (no wrap inside)",
            edit_rows(&one, |_, v| v[1] = (v[1] / std::f64::consts::TAU).rem_euclid(1.0)),
            30.0,
            Expect::Refused(&["within [0, 1]", "if the column holds turns", "multiply it by 2π"]),
        ),
        (
            "encoder in turns, four revolutions",
            edit_rows(&four, |_, v| v[1] = (v[1] / std::f64::consts::TAU).rem_euclid(1.0)),
            30.0,
            Expect::Refused(&["as a column of turns", "wraps at 1", "multiply it by 2π"]),
        ),
        (
            "encoder in gradians",
            edit_rows(&one, |_, v| v[1] *= 200.0 / core::f64::consts::PI),
            30.0,
            Expect::Refused(&["the encoder is in gradians (400 a turn)"]),
        ),
        (
            // 1000 × the spin, as a time column in ms would read it, but at 100 Hz.
            "gyro in mrad/s",
            edit_rows(&one, |_, v| v[2] *= 1000.0),
            30.0,
            Expect::Refused(&["the gyro is in mrad/s", "divide its column by 1000"]),
        ),
        (
            // 100 × gravity, 2% from mg's 101.97.
            "accelerometer in cm/s²",
            edit_rows(&one, |_, v| v[3] *= 100.0),
            30.0,
            Expect::Refused(&["in cm/s² (gal): multiply its column by 0.01"]),
        ),
        (
            // An uncalibrated accelerometer's bias: the heading as it was, the bias measured.
            "an accelerometer with a 10-mg bias",
            edit_rows(&one, |_, v| v[3] += 0.01 * g),
            30.0,
            Expect::Answered(&["gravity: the accelerometer saw 1.017", "A bias leaves the heading"]),
        ),
        (
            // Its scale 5% off: the tilt 5% off, the heading by up to tan 30°·5%·2.63° = 4.6′
            // (the tilt as solved, 5% over the paper's 2.5°; 4.3–4.4′ measured, 15 of its σ):
            // warned with that bound.
            "an accelerometer's scale 5% off",
            edit_rows(&one, |_, v| v[3] *= 1.05),
            30.0,
            Expect::Warned(&["gravity: the accelerometer saw 1.050", "heading by up to 4.56"]),
        ),
        (
            "time in ms",
            edit_rows(&one, |_, v| v[0] *= 1000.0),
            30.0,
            Expect::Refused(&["milliseconds"]),
        ),
        (
            "an increment record of which one row in 10 was logged",
            {
                let all = csv_with(42, &["gyro.output=\"increments\""]);
                let mut lines = all.lines();
                let header = lines.next().unwrap();
                core::iter::once(header)
                    .chain(lines.step_by(10))
                    .map(|l| format!("{l}\n"))
                    .collect()
            },
            30.0,
            Expect::Refused(&[
                "0.1000 × cos β·α̇",
                "1/10 of the angle turned in its interval",
                "keeps one row in 10",
            ]),
        ),
        (
            // Increments and encoder steps scale alike: the spin passes, the Earth rate reads
            // 1000 × slow.
            "an increment record's time in ms",
            edit_rows(&csv_with(42, &["gyro.output=\"increments\""]), |_, v| {
                v[0] *= 1000.0
            }),
            30.0,
            Expect::Refused(&[
                "× the horizontal Earth rate",
                "samples every 10.000 s (if its times are in milliseconds, divide them by 1000)",
            ]),
        ),
        (
            "one gyro sample 1e300 (four revolutions)",
            edit_rows(&four, |k, v| {
                if k == 10_000 {
                    v[2] = 1e300
                }
            }),
            30.0,
            Expect::Answered(&["outliers: 1", "line 10002"]),
        ),
        (
            "an 8-bit encoder (28 rows a count)",
            edit_rows(&one, |_, v| {
                let q = std::f64::consts::TAU / 256.0;
                v[1] = q * (v[1] / q).round()
            }),
            30.0,
            Expect::Warned(&["encoder:", "repeat the reading before them"]),
        ),
        (
            "increments of an undithered 6″ pulse counter",
            {
                let q = 6.0 * ARCSEC;
                let (mut angle, mut pulses) = (0.0, 0.0);
                edit_rows(&csv_with(42, &["gyro.output=\"increments\""]), |_, v| {
                    angle += v[2];
                    let now = (angle / q + 0.37f64).floor();
                    v[2] = (now - pulses) * q;
                    pulses = now;
                })
            },
            30.0,
            Expect::Warned(&["gyro: its increments are whole pulses of 6.00″"]),
        ),
        (
            "5″ rms of roll sway at 0.6 Hz (one revolution)",
            csv_with(
                42,
                &["base.sway=[{axis=\"roll\",rms_arcsec=5.0,frequency_hz=0.6,damping=0.1}]"],
            ),
            30.0,
            Expect::Warned(&["base motion: the gyro's noise near the rotation frequency"]),
        ),
        (
            "gyro and accelerometer all zero",
            edit_rows(&one, |_, v| (v[2], v[3]) = (0.0, 0.0)),
            30.0,
            Expect::Refused(&["reads no spin"]),
        ),
        (
            "record mirrored: encoder and gyro both negated",
            edit_rows(&one, |_, v| (v[1], v[2]) = (-v[1], -v[2])),
            30.0,
            Expect::Warned(&["the other hemisphere", "a mirror image"]),
        ),
        (
            "latitude's sign wrong (−30° given for a 30° record)",
            one.clone(),
            -30.0,
            Expect::Warned(&["the other hemisphere, latitude 30.000°"]),
        ),
        (
            "an unwrapped encoder reading 0.1% fast (a gear ratio off), four revolutions",
            edit_rows(
                &csv_with(42, &["sampling.duration_s=288", "encoder.wrapped=false"]),
                |_, v| v[1] *= 1.001,
            ),
            30.0,
            Expect::Warned(&["phase slip", "encoder scale off by +"]),
        ),
        (
            "a wrapped encoder 0.1% fast over one revolution from 0 (it reaches 2π·1.001, no wrap)",
            edit_rows(&one, |_, v| v[1] *= 1.001),
            30.0,
            Expect::Warned(&["phase slip", "encoder scale off by +"]),
        ),
        (
            "a wrapped encoder's angle written with π as 3.1416, four revolutions",
            edit_rows(&four, |_, v| v[1] *= 3.1416 / std::f64::consts::PI),
            30.0,
            Expect::Warned(&["wrapped readings span 6.2832000 rad a turn, not 2π"]),
        ),
        (
            "a wrapped encoder reading 0.1% fast (its counts per revolution off), four revolutions",
            edit_rows(&four, |_, v| v[1] *= 1.001),
            30.0,
            Expect::Refused(&["wrapped readings span 6.2894685 rad a turn", "2π/6.2894685"]),
        ),
        (
            "the vehicle yawing slowly, 10′ at 0.001 Hz (its rate the Earth's), four revolutions",
            csv_with(
                42,
                &[
                    "sampling.duration_s=288",
                    "base.motion=[{axis=\"yaw\",amplitude_arcsec=600.0,frequency_hz=0.001}]",
                ],
            ),
            30.0,
            Expect::Warned(&["gyro trend: the gyro's mean drifted", "--linear-drift"]),
        ),
        (
            "the vehicle turning steadily, 0.0063 °/s (10° at 10⁻⁴ Hz), four revolutions",
            csv_with(
                42,
                &[
                    "sampling.duration_s=288",
                    "base.motion=[{axis=\"yaw\",amplitude_arcsec=36000.0,frequency_hz=0.0001}]",
                ],
            ),
            30.0,
            Expect::Warned(&["heading: the gyro's once-per-revolution signal turned -0.6"]),
        ),
        (
            "latitude 45° given for a 30° record",
            one.clone(),
            45.0,
            Expect::Warned(&["Earth rate", "fits latitude ±29."]),
        ),
    ];
    let mut failures = Vec::new();
    for (name, text, latitude, expect) in cases {
        for method in [Method::Paper, Method::Optimal] {
            let got = solve(&text, latitude, method);
            // The table of outcomes, for `-- --nocapture`.
            println!("{name:<42} {:<8} {}", method.name(), outcome(&got));
            let problem = match (&expect, &got) {
                (Expect::Refused(needles), Err(e)) => needles
                    .iter()
                    .find(|n| !e.contains(**n))
                    .map(|n| format!("refused without `{n}`: {e}")),
                (Expect::Answered(needles), Ok(s)) => {
                    let z = azimuth_error(s) / (s.solution.sigma.azimuth / ARCMIN);
                    let text = warning_text(s);
                    if z.abs() > 3.0 {
                        Some(format!("{z:.1}σ off"))
                    } else {
                        needles
                            .iter()
                            .find(|n| !text.contains(**n))
                            .map(|n| format!("no warning `{n}`: {text}"))
                    }
                }
                (Expect::Warned(needles), Ok(s)) => {
                    let text = warning_text(s);
                    needles
                        .iter()
                        .find(|n| !text.contains(**n))
                        .map(|n| format!("no warning `{n}`: {text}"))
                }
                (_, Err(e)) => Some(format!("refused: {e}")),
                (_, Ok(s)) => Some(format!(
                    "answered {:+.2}′: {}",
                    azimuth_error(s),
                    warning_text(s)
                )),
            };
            if let Some(p) = problem {
                failures.push(format!("{name}, {}: {p}", method.name()));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A mirror image of a record (its encoder and its gyro negated, as a user who negates the
/// wrong one of them to pass the spin check makes it) is the same instrument's record in the
/// other hemisphere: it solves there, at −φ, with the heading `180° − A`, and its warning at φ
/// names that heading and the true one, `A`. So does a true record solved at −φ. The paper
/// scenario's base is tilted (1.5°, −2°): at 30° the wrong hemisphere moves the Earth-rate ratio
/// by about 2·tan φ·tilt ≈ 4%, many times its σ.
#[test]
fn a_mirror_image_is_the_other_hemisphere() {
    let one = csv_of(42, 72.0);
    let mirrored = edit_rows(&one, |_, v| (v[1], v[2]) = (-v[1], -v[2]));
    for method in [Method::Paper, Method::Optimal] {
        let true_heading = solve(&one, 30.0, method).unwrap().solution.attitude.azimuth;
        let south = solve(&mirrored, -30.0, method).unwrap();
        // The mirror symmetry: A' = 180° − A, to the rounding of two solves.
        let mirrored_heading = south.solution.attitude.azimuth;
        let sum = wrap_pi(true_heading + mirrored_heading - std::f64::consts::PI);
        assert!(sum.abs() < 1e-9, "{method:?}: A + A' − 180° = {sum:e} rad");
        assert!(
            (south.solution.earth_rate_ratio - 1.0).abs() < 5.0 * south.solution.sigma.azimuth,
            "{method:?}: the mirror fits −30°: {}",
            south.solution.earth_rate_ratio
        );
        // Warned of at 30°, the true heading and the mirror's named.
        let e = warning_text(&solve(&mirrored, 30.0, method).unwrap());
        let heading = |a: f64| format!("heading {:.3}°", a / DEG);
        let mirror = format!("to be negated ({})", heading(true_heading));
        let other = format!("latitude -30.000° ({})", heading(mirrored_heading));
        for needle in [mirror, other] {
            assert!(e.contains(&needle), "{method:?}: no `{needle}` in: {e}");
        }
        // The true record at −30° is warned of, naming the heading at 30°.
        let e = warning_text(&solve(&one, -30.0, method).unwrap());
        let needle = format!("latitude 30.000° ({})", heading(true_heading));
        assert!(e.contains(&needle), "{method:?}: no `{needle}` in: {e}");
    }
}

/// The navigation-grade instrument's own records raise no false warning: none but the Earth
/// rate's, which its encoder's uncalibrated 1″ eccentricity earns (1.007 × on average, many σ
/// at four revolutions: the hint names it).
///
/// - **Phase slip.** Its accelerometer's bias instability puts 3–6 times more noise (in σ) near
///   the rotation frequency than its sample-to-sample scatter, and more still below it, and the
///   phase check took the scatter for its σ: 8σ "slips" on records with nothing wrong (and on
///   the spin-up, which the solution does not use). Before the change 24 of these records'
///   first 40 were warned of. The check's σ now carries the noise near the rotation frequency
///   as the solution measures it; its z then has an rms of 1.1–2.0 (50 seeds of each length,
///   at most 7.2), the rest of the bias instability's noise below the rotation frequency, so
///   5σ alone would still warn of a few in a hundred; the heading share (a slip warned of only
///   when its heading error is above half the heading's σ) keeps them silent. A slip of 0.1%
///   of the encoder's scale is still warned of (the table's case).
/// - **Outliers in a slow spin-up.** Its gyro reads 0 pulses a sample, then 1 now and then: a
///   60-s spin-up's first pulses were outliers against a scale of zero (83 rows, "∞ × the
///   readings' scatter"). A pulse on the channel's lattice one step from its neighbours' median
///   is now quantization, and outliers are warned of in the rows solved only.
#[test]
fn the_navigation_grade_instruments_own_records_raise_no_false_warning() {
    let mut warned = Vec::new();
    for seed in 1..=5 {
        for (spin_up, steady) in [(0.0, 72.0), (0.0, 108.0), (0.0, 144.0), (0.0, 288.0)]
            .into_iter()
            .chain([(20.0, 108.0), (20.0, 144.0), (20.0, 288.0), (60.0, 144.0)])
        {
            let sc = common::scenario(
                "navigation-grade",
                &[
                    &format!("platform.spin_up_s={spin_up}"),
                    &format!("sampling.duration_s={}", spin_up + steady),
                ],
            );
            let solved = optimal_of(&sc, seed);
            let others: Vec<String> = solved
                .warnings
                .iter()
                .map(|w| w.to_string())
                .filter(|w| !w.starts_with("Earth rate:"))
                .collect();
            if !others.is_empty() {
                warned.push(format!("seed {seed}, {spin_up} + {steady} s: {others:?}"));
            }
        }
    }
    assert!(warned.is_empty(), "{}", warned.join("\n"));
}

/// `sc`'s record of `seed`, written as CSV and solved by the optimal method at its own site.
fn optimal_of(sc: &Scenario, seed: u64) -> Solved {
    let mut bytes = Vec::new();
    Simulator::new(sc).record(seed).write(&mut bytes).unwrap();
    let record = Record::read(&bytes[..], "nav.csv").unwrap();
    let setup = Setup::new(sc.site(), sc.geometry()).unwrap();
    northfinder_solve::solve(&record, "nav.csv", &setup, Method::Optimal, Pairing::All).unwrap()
}

/// A base yawing near the rotation frequency (2″ rms from 0.01 to 0.02 Hz; the rotation's is
/// 0.0139 Hz), four revolutions of the navigation-grade instrument: the gyro reads the yaw's rate
/// as the Earth's and nothing beside the rotation frequency shows it, so the σ is the
/// revolutions' spread's (`northfinder_core::spread`), and `solve` must say why it is large.
/// Measured on 40 records: 34 warned (85%); the no-false-warning test above holds the still and
/// the swaying records to none. Of these ten (fixed seeds), at least 6: P(X ≤ 5) = 1.4% for
/// p = 0.85.
#[test]
fn a_base_yawing_at_the_rotation_frequency_is_named() {
    let mut warned = 0;
    for seed in 1..=10 {
        let sc = common::scenario(
            "navigation-grade",
            &[
                "sampling.duration_s=288",
                "base.vibration=[{axis=\"yaw\",rms_arcsec=2.0,low_hz=0.01,high_hz=0.02}]",
            ],
        );
        let solved = optimal_of(&sc, seed);
        let named = solved.warnings.iter().any(|w| {
            let w = w.to_string();
            w.starts_with("noise at the rotation frequency") && w.contains("the base yaws")
        });
        warned += usize::from(named);
    }
    assert!(warned >= 6, "{warned} of 10 warned");
}

/// A gap in an increment record: a pulse counter that counted through it holds the gap's
/// pulses in the row after it, one that lost them one sample's. Either was a spike to the
/// screen, repaired to its neighbours' mean, which put that interval's rate hundreds of times
/// too low: a 3-s gap moved the navigation-grade heading 7–8° and its σ to 600′–1100′. Now each
/// row after a gap is judged as one interval's and released over the whole gap (the
/// counter's increment as it is, the lost one's taken across the gap, and said so). Four
/// seeds, a 3-s gap at 60 s, both kinds: each answered within 3σ (the σ grows: 9′–19′ against
/// 6′), with the gaps' warning.
#[test]
fn an_increment_records_gaps_keep_its_heading() {
    let sc = common::scenario("navigation-grade", &[]);
    let setup = Setup::new(sc.site(), sc.geometry()).unwrap();
    let truth = sc.truth().attitude.azimuth;
    for seed in 1..=4 {
        let mut bytes = Vec::new();
        Simulator::new(&sc).record(seed).write(&mut bytes).unwrap();
        let text = String::from_utf8(bytes).unwrap();
        for counted in [true, false] {
            // Rows 6000–6300 (60–63 s) lost; the counter's pulses in them added to the next.
            let mut pulses = 0.0;
            let mut out = String::new();
            for (k, line) in text.lines().enumerate() {
                let data = k.checked_sub(1);
                let mut v: Vec<String> = line.split(',').map(str::to_owned).collect();
                if let Some(i) = data {
                    let gyro: f64 = v[2].parse().unwrap();
                    if (6000..6300).contains(&i) {
                        pulses += gyro;
                        continue;
                    }
                    if counted && pulses != 0.0 {
                        v[2] = format!("{}", gyro + pulses);
                    }
                    pulses = 0.0;
                }
                out.push_str(&v.join(","));
                out.push('\n');
            }
            let record = Record::read(out.as_bytes(), "gap.csv").unwrap();
            let solved =
                northfinder_solve::solve(&record, "gap.csv", &setup, Method::Optimal, Pairing::All)
                    .unwrap();
            let sigma = solved.solution.sigma.azimuth;
            let z = wrap_pi(solved.solution.attitude.azimuth - truth) / sigma;
            let text = warning_text(&solved);
            assert!(z.abs() < 3.0, "seed {seed}, counted {counted}: {z}σ");
            assert!(
                sigma < 30.0 * ARCMIN,
                "seed {seed}, counted {counted}: σ {sigma}"
            );
            assert!(text.contains("gaps: 1"), "{text}");
            assert_eq!(
                text.contains("held one sample's pulses"),
                !counted,
                "{text}"
            );
            assert!(!text.contains("outliers"), "{text}");
        }
    }
}

/// The sway of `amplitude` ″ of pitch at `harmonic` times the paper platform's rotation
/// frequency (1/72 Hz).
fn pitch_sway(amplitude: f64, harmonic: f64) -> String {
    format!(
        "base.motion=[{{axis=\"pitch\",amplitude_arcsec={amplitude},frequency_hz={}}}]",
        harmonic / 72.0
    )
}

/// The warning of a sway at twice the rotation frequency, if any.
fn sway_warned(s: &Solved) -> Option<northfinder_solve::checks::physics::Sway> {
    s.warnings.iter().find_map(|w| match w {
        northfinder_solve::Warning::SwayAtTwice(sway) => Some(*sway),
        _ => None,
    })
}

/// A base swaying at twice the rotation frequency: its tilt θ(t) = A·sin(2ωt + p), seen by a
/// sensor turning at ω, is halves of A at ω and at 3ω, so the heading takes a bias no window
/// can reject, and the line at 3ω shows it.
/// - Noise-free, 1″ of pitch, eight phases of the sway (seeds): each is warned of, its heading
///   error within the bound the warning gives (the bound is the worst phase's, so the largest
///   error of the eight is more than half of it).
/// - With the paper's noise, 1″ (a 3ω line near 50 of its σ, its bias 8′–13′ beside a σ of
///   7′): each of three seeds warned, the error within the bound. 1″ at 4ω (its halves at 3ω
///   and 5ω, none at ω): no such warning, the answer within 2 of its σ.
#[test]
fn a_sway_at_twice_the_rotation_frequency_is_named() {
    let twice = pitch_sway(1.0, 2.0);
    let mut largest: f64 = 0.0;
    for seed in 1..=8 {
        let sc = common::noise_free_paper(&[&twice]);
        let mut bytes = Vec::new();
        Simulator::new(&sc).record(seed).write(&mut bytes).unwrap();
        let solved = solve(std::str::from_utf8(&bytes).unwrap(), 30.0, Method::Optimal).unwrap();
        let sway = sway_warned(&solved).unwrap_or_else(|| panic!("seed {seed}: not warned"));
        let (error, bound) = (azimuth_error(&solved).abs(), sway.heading() / ARCMIN);
        assert!(error <= bound, "seed {seed}: {error}′ against {bound}′");
        largest = largest.max(error / bound);
    }
    assert!(largest > 0.5, "the largest error {largest} of the bound");

    for seed in 1..=3 {
        let solved = solve(&csv_with(seed, &[&twice]), 30.0, Method::Optimal).unwrap();
        let sway = sway_warned(&solved).unwrap_or_else(|| panic!("seed {seed}: not warned"));
        assert!(sway.gyro.0 > 20.0, "seed {seed}: {sway:?}");
        let (error, bound) = (azimuth_error(&solved).abs(), sway.heading() / ARCMIN);
        assert!(error <= bound, "seed {seed}: {error}′ against {bound}′");
        assert!(warning_text(&solved).contains("spin the platform at another rate"));

        let four = solve(
            &csv_with(seed, &[&pitch_sway(1.0, 4.0)]),
            30.0,
            Method::Optimal,
        )
        .unwrap();
        assert!(
            sway_warned(&four).is_none(),
            "seed {seed}: {}",
            warning_text(&four)
        );
        let z = azimuth_error(&four) * ARCMIN / four.solution.sigma.azimuth;
        assert!(z.abs() < 2.0, "seed {seed}: {z}σ");
    }
}

/// A noise-free record raises no warning: there the σ's of every check are round-off, and any
/// round-off "many σ" (the gyro-trend check warned of 10⁴⁹ σ, 0.0′, on the south-reversed
/// vector before its floor). The two noise-free vectors (`vectors/README.md`), by each
/// streaming method.
#[test]
fn a_noise_free_record_raises_no_warning() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vectors");
    for (name, latitude, height) in [
        ("paper-noiseless.csv", 30.0, 50.0),
        ("south-reversed-3rev.csv", -42.5, 0.0),
    ] {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        let record = Record::read(text.as_bytes(), name).unwrap();
        let site = northfinder_core::earth::Site {
            latitude: latitude * DEG,
            height,
        };
        let setup = Setup::new(site, northfinder_core::Geometry::PAPER).unwrap();
        for method in [Method::Paper, Method::Sine, Method::Optimal] {
            let solved =
                northfinder_solve::solve(&record, name, &setup, method, Pairing::All).unwrap();
            assert!(
                solved.warnings.is_empty(),
                "{name}, {method:?}: {}",
                warning_text(&solved)
            );
        }
    }
}

/// A logger started 3 s before the motor and stopped 3 s after the platform: the rows at rest
/// (the encoder reading one angle, the gyro without the spin) are left out with a warning, and
/// the answer is the turning record's to the bit. Without that, the rest at the end joins the
/// last revolution (this record ends on one) and wrecks it.
#[test]
fn rest_at_the_records_ends_is_left_out() {
    let one = csv_of(42, 72.0);
    let lines: Vec<&str> = one.lines().collect();
    let fields = |l: &str| {
        l.split(',')
            .map(|f| f.parse().unwrap())
            .collect::<Vec<f64>>()
    };
    let (first, last) = (fields(lines[1]), fields(lines[lines.len() - 1]));
    let mut text = format!("{}\n", lines[0]);
    for k in (1..=300).rev() {
        let t = first[0] - 0.01 * k as f64;
        text += &format!("{t},{},{},{}\n", first[1], 1e-5, first[3]);
    }
    for l in &lines[1..] {
        text += &format!("{l}\n");
    }
    for k in 1..=300 {
        let t = last[0] + 0.01 * k as f64;
        text += &format!("{t},{},{},{}\n", last[1], 1e-5, last[3]);
    }
    for method in [Method::Paper, Method::Optimal] {
        let clean = solve(&one, 30.0, method).unwrap();
        let rested = solve(&text, 30.0, method).unwrap();
        assert_eq!(rested.solution, clean.solution, "{method:?}");
        let warned = warning_text(&rested);
        for needle in [
            "rest: the platform stood still at the start (300 rows",
            "at the end (300 rows",
        ] {
            assert!(
                warned.contains(needle),
                "{method:?}: no `{needle}` in {warned}"
            );
        }
    }
}

/// One line: the refusal, or the answer's error in σ and arcmin with its warnings.
fn outcome(got: &Result<Solved, String>) -> String {
    match got {
        Err(e) => format!("refused: {e}"),
        Ok(s) => {
            let sigma = s.solution.sigma.azimuth / ARCMIN;
            let error = azimuth_error(s);
            format!(
                "{error:+.2}′ (σ {sigma:.2}′, {:+.1}σ); {}",
                error / sigma,
                warning_text(s)
            )
        }
    }
}

fn warning_text(s: &Solved) -> String {
    s.warnings
        .iter()
        .map(|w| w.to_string())
        .collect::<Vec<_>>()
        .join(" | ")
}

/// One random mutation of a record (see the module docs).
#[derive(Clone, Debug)]
enum Mutation {
    None,
    Gap {
        at: usize,
        len: usize,
    },
    Scale {
        column: usize,
        factor: f64,
    },
    Spike {
        row: usize,
        column: usize,
        value: f64,
    },
    Bytes {
        at: Vec<(usize, u8)>,
    },
    Swap {
        a: usize,
        b: usize,
    },
}

/// The factors a column is mislabelled by in practice: sign, g, degrees, ms, increments and
/// rates, scale errors, a dead channel.
const FACTORS: [f64; 14] = [
    -1.0,
    1.0 / 9.80665,
    9.80665,
    57.295_779_513_082_32,
    0.017_453_292_519_943_295,
    1000.0,
    0.001,
    0.01,
    100.0,
    206_264.806_247_096_36,
    0.0,
    1.05,
    0.95,
    1.001,
];

fn mutated(base: &str, m: &Mutation) -> String {
    match m {
        Mutation::None => base.to_owned(),
        Mutation::Gap { at, len } => without_rows(base, *at, at + len),
        Mutation::Scale { column, factor } => edit_rows(base, |_, v| v[*column] *= factor),
        Mutation::Spike { row, column, value } => edit_rows(base, |k, v| {
            if k == *row {
                v[*column] = *value;
            }
        }),
        Mutation::Bytes { at } => {
            let mut bytes = base.as_bytes().to_vec();
            for &(i, b) in at {
                let i = i % bytes.len();
                bytes[i] = b;
            }
            String::from_utf8_lossy(&bytes).into_owned()
        }
        Mutation::Swap { a, b } => edit_rows(base, |_, v| v.swap(*a, *b)),
    }
}

fn mutation() -> impl proptest::strategy::Strategy<Value = Mutation> {
    use proptest::prelude::*;
    prop_oneof![
        Just(Mutation::None),
        (0usize..7000, 1usize..1500).prop_map(|(at, len)| Mutation::Gap { at, len }),
        (0usize..4, 0usize..FACTORS.len()).prop_map(|(column, f)| Mutation::Scale {
            column,
            factor: FACTORS[f]
        }),
        (
            0usize..7200,
            1usize..4,
            prop_oneof![
                Just(1e300),
                Just(-1e300),
                Just(1e10),
                Just(0.0),
                -1.0f64..1.0,
                -100.0f64..100.0
            ]
        )
            .prop_map(|(row, column, value)| Mutation::Spike { row, column, value }),
        proptest::collection::vec((0usize..400_000, any::<u8>()), 1..6)
            .prop_map(|at| Mutation::Bytes { at }),
        (0usize..4, 0usize..4).prop_map(|(a, b)| Mutation::Swap { a, b }),
    ]
}

/// Counts of the fuzz's outcomes (refused, warned, answered clean), printed to standard error
/// every 1000 records (`--nocapture` shows them).
static TALLY: [std::sync::atomic::AtomicUsize; 3] = [
    std::sync::atomic::AtomicUsize::new(0),
    std::sync::atomic::AtomicUsize::new(0),
    std::sync::atomic::AtomicUsize::new(0),
];

fn tally(got: &Result<Solved, String>) {
    use std::sync::atomic::Ordering::Relaxed;
    let k = match got {
        Err(_) => 0,
        Ok(s) if !s.warnings.is_empty() => 1,
        Ok(_) => 2,
    };
    TALLY[k].fetch_add(1, Relaxed);
    let n: usize = TALLY.iter().map(|t| t.load(Relaxed)).sum();
    if n.is_multiple_of(1000) {
        let [r, w, a] = [0, 1, 2].map(|i| TALLY[i].load(Relaxed));
        eprintln!(
            "fuzz: {n} records: {r} refused, {w} answered with a warning, {a} answered clean"
        );
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(64),
        failure_persistence: None,
        .. proptest::prelude::ProptestConfig::default()
    })]

    /// No mutated record is answered more than 4σ + 0.5′ from the truth without a warning.
    #[test]
    fn no_confident_wrong_answer(
        seed in 0u64..8,
        optimal in proptest::bool::ANY,
        m in mutation(),
    ) {
        let base = csv_of(seed, 72.0);
        let text = mutated(&base, &m);
        let method = if optimal { Method::Optimal } else { Method::Paper };
        let got = solve(&text, 30.0, method);
        tally(&got);
        if let Ok(s) = got {
            let err = azimuth_error(&s).abs();
            let sigma = s.solution.sigma.azimuth / ARCMIN;
            proptest::prop_assert!(
                err <= 4.0 * sigma + 0.5 || !s.warnings.is_empty(),
                "{m:?}, {}: {err:.3}′ off with σ {sigma:.3}′ and no warning",
                method.name()
            );
        }
    }
}

/// The noise beside the rotation frequency is calibrated: on the paper instrument (white noise,
/// one revolution) the square of the σ's ratio to what the white noise gives is 1.1157²·L (the
/// coverage factor), L the level [`northfinder_core::beside::Solved::heading_level`] sets:
/// χ²₁₂/12 over the twelve harmonic coefficients, or harmonic 3's χ²₂/2 where that is more than
/// 5.4564 times the other ten's χ²₁₀/10 and the larger. E[L] = 1.0648 and sd(L) = 0.6224 (4·10⁵
/// draws of twelve squared normals in Python, SE 0.001: `random.seed(1)`); so the ratio² has
/// mean 1.2447·1.0648 = 1.3254 and sd 1.2447·0.6224 = 0.7747, and the mean over 40 records lies
/// within 1.3254 ± 4·0.7747/√40 = 1.3254 ± 0.490. With 5″ rms of roll sway at 0.6 Hz (ζ = 0.1, whose
/// floor below the resonance reaches the rotation frequency itself, where no window rejects it)
/// every record's ratio is beyond the warning's 3.
#[test]
fn the_noise_beside_the_rotation_frequency_is_calibrated() {
    let ratio = |text: &str| {
        let solved = solve(text, 30.0, Method::Optimal).unwrap();
        northfinder_solve::checks::physics::beside_ratio(&solved.solution).unwrap()
    };
    let n = 40;
    let mean_square = (1..=n)
        .map(|seed| ratio(&csv_of(seed, 72.0)).powi(2))
        .sum::<f64>()
        / n as f64;
    println!("beside ratio², mean over {n} white-noise records: {mean_square:.3}");
    assert!((mean_square - 1.3254).abs() < 0.490, "{mean_square}");
    let sway = "base.sway=[{axis=\"roll\",rms_arcsec=5.0,frequency_hz=0.6,damping=0.1}]";
    for seed in 1..=5 {
        let r = ratio(&csv_with(seed, &[sway]));
        println!("beside ratio with 5″ of roll sway, seed {seed}: {r:.1}");
        assert!(
            r > northfinder_solve::checks::physics::BESIDE_WARN,
            "seed {seed}: {r}"
        );
    }
}
