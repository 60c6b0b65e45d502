//! `sweep`: one parameter stepped over values or a range, as a table, JSON, CSV and a chart.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

use std::fs;

mod common;

use common::*;

/// The rows of a sweep table: (value, method, the numeric cells).
fn sweep_rows(stdout: &str) -> Vec<(f64, String, Vec<f64>)> {
    stdout
        .lines()
        .filter_map(|line| {
            let t: Vec<&str> = line.split_whitespace().collect();
            if t.len() != 11 {
                return None;
            }
            let value = t[0].parse::<f64>().ok()?;
            let cells: Option<Vec<f64>> = t[2..]
                .iter()
                .filter(|c| !matches!(**c, "budget" | "crlb"))
                .map(|c| c.parse::<f64>().ok())
                .collect();
            Some((value, t[1].to_owned(), cells?))
        })
        .collect()
}

#[test]
fn sweep_values_table_lists_every_value_and_method() {
    let r = ok(paper_cmd(
        "sweep",
        &[
            "--param",
            "gyro.white_noise_deg_h",
            "--values",
            "0.02,0.05,0.1",
            "--trials",
            "8",
            "--method",
            "paper,optimal",
        ],
    ));
    let rows = sweep_rows(&r.stdout);
    let got: Vec<(f64, &str)> = rows.iter().map(|(v, m, _)| (*v, m.as_str())).collect();
    assert_eq!(
        got,
        [
            (0.02, "paper"),
            (0.02, "optimal"),
            (0.05, "paper"),
            (0.05, "optimal"),
            (0.1, "paper"),
            (0.1, "optimal"),
        ],
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("gyro.white_noise_deg_h"), "{}", r.stdout);
    assert!(r.stdout.contains("budget"), "{}", r.stdout);
    // White noise only, common random numbers: σ and the prediction both scale with the noise.
    for m in ["paper", "optimal"] {
        let sigma: Vec<f64> = rows.iter().filter(|r| r.1 == m).map(|r| r.2[0]).collect();
        assert!(sigma[0] < sigma[1] && sigma[1] < sigma[2], "{m}: {sigma:?}");
    }
}

#[test]
fn sweep_range_json_and_csv() {
    let dir = tmp();
    let csv = dir.path().join("sweep.csv");
    let v = ok(paper_cmd(
        "sweep",
        &[
            "--param",
            "sampling.duration_s",
            "--range",
            "72:216:3",
            "--trials",
            "6",
            "--seed",
            "9",
            "--method",
            "sine",
            "--json",
            "--csv",
            p(&csv),
        ],
    ))
    .json();
    assert_eq!(
        v["parameter"].as_str(),
        Some("sampling.duration_s"),
        "{v:#}"
    );
    assert_eq!(
        v["values"],
        serde_json::json!([72.0, 144.0, 216.0]),
        "{v:#}"
    );
    assert_eq!(v["methods"], serde_json::json!(["sine"]), "{v:#}");
    assert_eq!(v["trials"].as_u64(), Some(6));
    assert_eq!(v["seed"].as_u64(), Some(9));
    let points = v["points"].as_array().expect("points");
    assert_eq!(points.len(), 3, "{v:#}");
    for (point, value) in points.iter().zip([72.0, 144.0, 216.0]) {
        assert_eq!(num(point, "value"), value);
        assert_eq!(point["method"].as_str(), Some("sine"));
        assert_eq!(point["predicted_source"].as_str(), Some("budget"));
        for key in [
            "predicted_azimuth_sigma_arcmin",
            "azimuth_crlb_arcmin",
            "azimuth_reported_sigma_arcmin",
        ] {
            assert!(num(point, key) > 0.0, "{key}: {point:#}");
        }
        for key in [
            "azimuth_error_arcmin",
            "pitch_error_arcsec",
            "roll_error_arcsec",
        ] {
            for stat in ["mean", "std", "rms", "p95_abs", "max_abs"] {
                assert!(
                    num(&point[key], stat).is_finite(),
                    "{key}.{stat}: {point:#}"
                );
            }
        }
    }
    // The predicted σ falls as 1/√T.
    let pred: Vec<f64> = points
        .iter()
        .map(|p| num(p, "predicted_azimuth_sigma_arcmin"))
        .collect();
    assert!((pred[0] / pred[2] - 3f64.sqrt()).abs() < 1e-3, "{pred:?}");

    let rows = lines(&csv);
    assert_eq!(rows.len(), 4, "{rows:#?}");
    let header: Vec<&str> = rows[0].split(',').collect();
    for column in [
        "parameter",
        "value",
        "method",
        "azimuth_std_arcmin",
        "azimuth_rms_arcmin",
        "azimuth_bias_arcmin",
        "azimuth_p95_abs_arcmin",
        "predicted_azimuth_sigma_arcmin",
        "predicted_source",
        "predicted_azimuth_bias_arcmin",
        "azimuth_reported_sigma_arcmin",
        "pitch_std_arcsec",
        "roll_std_arcsec",
    ] {
        assert!(header.contains(&column), "no `{column}` in {header:?}");
    }
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (row, point) in rows[1..].iter().zip(points) {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells.len(), header.len(), "{row}");
        assert_eq!(cells[col("parameter")], "sampling.duration_s");
        let std: f64 = cells[col("azimuth_std_arcmin")].parse().unwrap();
        assert!((std - num(&point["azimuth_error_arcmin"], "std")).abs() < 1e-12);
    }
}

#[test]
fn sweep_log_range_is_geometric() {
    let v = ok(paper_cmd(
        "sweep",
        &[
            "--param",
            "gyro.white_noise_deg_h",
            "--range",
            "0.01:1:3",
            "--log",
            "--trials",
            "2",
            "--json",
        ],
    ))
    .json();
    let values: Vec<f64> = v["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(values.len(), 3);
    assert!((values[1] - 0.1).abs() < 1e-12, "{values:?}");
}

#[test]
fn sweep_refuses_bad_keys_values_and_ranges() {
    let base = ["--trials", "2"];
    let with = |extra: &[&str]| {
        let mut a = extra.to_vec();
        a.extend(base);
        paper_cmd("sweep", &a)
    };
    fails(
        with(&["--param", "sampling.durations", "--values", "72"]),
        &["`sampling.durations`", "no such scenario key", "duration_s"],
    );
    fails(
        with(&["--param", "gyro.output", "--values", "1"]),
        &["`gyro.output`", "not a number"],
    );
    fails(
        with(&["--param", "site.latitude_deg", "--values", "30,95"]),
        &["`site.latitude_deg` = 95", "out of range"],
    );
    fails(
        with(&["--param", "site.latitude_deg", "--values", "30,x"]),
        &["`x`", "not a finite number"],
    );
    fails(
        with(&["--param", "site.latitude_deg", "--range", "0:10"]),
        &["`0:10`", "START:STOP:STEPS"],
    );
    fails(
        with(&["--param", "site.latitude_deg", "--range", "0:10:3", "--log"]),
        &["`0:10:3`", "positive"],
    );
    fails(
        with(&["--param", "site.latitude_deg", "--range", "0:10:1"]),
        &["`0:10:1`", "at least 2"],
    );
    // Half a revolution cannot be solved: the value and the method are named.
    fails(
        with(&["--param", "sampling.duration_s", "--values", "36"]),
        &["`sampling.duration_s` = 36", "optimal method", "revolution"],
    );
    // A `[[base.motion]]` term the scenario does not have (the paper's vehicle is still).
    fails(
        with(&["--param", "base.motion.0.frequency_hz", "--values", "0.3"]),
        &[
            "`base.motion.0.frequency_hz`",
            "no `[[base.motion]]` entries",
        ],
    );
    // Neither --values nor --range; both.
    fails(with(&["--param", "site.latitude_deg"]), &["--range"]);
    fails(
        with(&[
            "--param",
            "site.latitude_deg",
            "--values",
            "1",
            "--range",
            "1:2:2",
        ]),
        &["cannot be used with"],
    );
}

/// A `[[base.motion]]` term's key is swept by its index, and the plot's axis names it so.
#[test]
fn sweep_steps_a_base_motion_term() {
    let dir = tmp();
    let svg = dir.path().join("sway.svg");
    let nav = root().join("scenarios/navigation-grade.toml");
    let r = ok([
        "sweep",
        "--scenario",
        p(&nav),
        "--param",
        "base.motion.0.frequency_hz",
        "--values",
        "0.3,0.6",
        "--trials",
        "2",
        "--set",
        "base.motion.1.amplitude_arcsec=0.0",
        "--plot",
        p(&svg),
    ]);
    assert_eq!(sweep_rows(&r.stdout).len(), 2, "{}", r.describe());
    let text = fs::read_to_string(&svg).expect("the plot is written");
    assert!(
        text.contains("term 0 frequency: base.motion.0.frequency_hz (Hz)"),
        "no axis label with the term and its unit"
    );
}

#[test]
fn sweep_plot_writes_the_chart_after_the_results() {
    let dir = tmp();
    let svg = dir.path().join("sweep.svg");
    let r = ok(paper_cmd(
        "sweep",
        &[
            "--param",
            "gyro.white_noise_deg_h",
            "--values",
            "0.05",
            "--trials",
            "2",
            "--plot",
            p(&svg),
        ],
    ));
    assert_eq!(sweep_rows(&r.stdout).len(), 1, "{}", r.describe());
    let text = fs::read_to_string(&svg).expect("the plot is written");
    assert!(
        text.contains("gyro.white_noise_deg_h (°/h)"),
        "no axis label with its unit"
    );
}

/// A value the solver cannot support is refused and the sweep goes on; only a sweep with
/// nothing solved fails, naming the first refusal.
#[test]
fn sweep_refuses_points_it_cannot_solve_and_goes_on() {
    let dir = tmp();
    let csv = dir.path().join("sweep.csv");
    // 36 s at 5 °/s is half a revolution.
    let half_and_one = [
        "--param",
        "sampling.duration_s",
        "--values",
        "36,72",
        "--trials",
        "4",
    ];
    let r = ok(paper_cmd(
        "sweep",
        &[&half_and_one[..], &["--csv", p(&csv)]].concat(),
    ));
    assert!(
        r.stdout
            .contains("refused: Monte Carlo trial 0: the record holds 0.5000 revolutions"),
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("refused: 1 of 2 points"), "{}", r.stdout);
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        rows.lines().count(),
        2,
        "header and the one solved point:\n{rows}"
    );
    let r = ok(paper_cmd(
        "sweep",
        &[&half_and_one[..], &["--json"]].concat(),
    ));
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["points"].as_array().unwrap().len(), 1);
    assert_eq!(v["refused"][0]["value"], 36.0);
    // The default method.
    assert_eq!(v["refused"][0]["method"], "optimal");
    fails(
        paper_cmd(
            "sweep",
            &[
                "--param",
                "sampling.duration_s",
                "--values",
                "18,36",
                "--trials",
                "4",
            ],
        ),
        &["sampling.duration_s", "= 18", "revolution"],
    );
}
