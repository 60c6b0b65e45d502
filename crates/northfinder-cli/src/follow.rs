//! `northfinder solve --follow`: a record read as it grows, an estimate after every revolution.
//!
//! The rows go through the same streaming loop as the batch solve
//! ([`northfinder_solve::solve_stream`]), so the final answer is the batch answer to the bit; a
//! method that cannot run row by row is refused by name before anything is read.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::Result;
use northfinder_core::units::{ARCMIN, DEG};
use northfinder_core::Solution;
use northfinder_solve::record::{Reader, RecordError};
use northfinder_solve::{solve_stream, Assessed, Method, Pairing, Row, Setup, SolveError, Solved};

use crate::emit;

/// How often a file that has stopped growing is looked at again.
const POLL: Duration = Duration::from_millis(100);

/// Reads `path` (`-` for standard input) line by line as it grows, solves it, and prints each
/// whole revolution's estimate (a line of text, or a JSON object a line). A file is waited on
/// until it has not grown for `idle`, and refused if it shrinks; standard input is read to its
/// end.
pub fn follow(
    path: &Path,
    setup: &Setup,
    method: Method,
    pairing: Pairing,
    idle: Duration,
    json: bool,
) -> Result<Solved> {
    let name = path.display().to_string();
    if !method.streams() {
        // Refused by name before anything is opened or read.
        let refusal = SolveError::CannotStream { method };
        return Err(northfinder_solve::Error::solve(&name, |_| 0, refusal).into());
    }
    let stdin = path.as_os_str() == "-";
    let source: Box<dyn BufRead> = if stdin {
        Box::new(BufReader::new(std::io::stdin()))
    } else {
        Box::new(BufReader::new(std::fs::File::open(path).map_err(
            |source| RecordError::Io {
                file: name.clone(),
                source,
            },
        )?))
    };
    let mut last = (0u64, Instant::now());
    let wait = |reader: &Reader<Box<dyn BufRead>>| -> Result<bool> {
        if stdin {
            return Ok(false);
        }
        let bytes = reader.bytes();
        if bytes > last.0 {
            last = (bytes, Instant::now());
        }
        if last.1.elapsed() >= idle {
            return Ok(false);
        }
        truncated(path, &name, bytes)?;
        std::thread::sleep(POLL);
        Ok(true)
    };
    let revolution = |n: u32, row: &Row, estimate: Result<Assessed, SolveError>| match estimate {
        Ok(a) => emit(&progress(n, row.time, &a.solution, json)),
        Err(e) => emit(&format!("revolution {n}: no estimate yet: {e}\n")),
    };
    solve_stream(
        Reader::new(source, &name),
        setup,
        method,
        pairing,
        wait,
        revolution,
    )
}

/// One revolution's line.
fn progress(revolution: u32, time: f64, s: &Solution, json: bool) -> String {
    let a = &s.attitude;
    if json {
        let v = serde_json::json!({
            "revolution": revolution,
            "time_s": time,
            "azimuth_deg": a.azimuth / DEG,
            "azimuth_sigma_deg": s.sigma.azimuth / DEG,
            "pitch_deg": a.pitch / DEG,
            "roll_deg": a.roll / DEG,
        });
        format!("{v}\n")
    } else {
        format!(
            "revolution {revolution:>3}  t = {time:>9.2} s  azimuth {:>10.5}° ± {:.3}′  pitch {:>8.5}°  roll {:>8.5}°\n",
            a.azimuth / DEG,
            s.sigma.azimuth / ARCMIN,
            a.pitch / DEG,
            a.roll / DEG
        )
    }
}

/// An error if the file now holds fewer bytes than were read from it: it was truncated (or
/// replaced) while it was being followed, and what was read no longer stands for it.
fn truncated(path: &Path, name: &str, read: u64) -> Result<()> {
    let len = std::fs::metadata(path)
        .map_err(|source| RecordError::Read {
            file: name.to_owned(),
            source,
        })?
        .len();
    if len < read {
        return Err(anyhow::anyhow!(
            "record `{name}` was truncated while it was being followed: it now holds {len} \
             bytes, {read} had been read; start again on the new file"
        ));
    }
    Ok(())
}
