//! `northfinder solve --follow`: a record read as it grows, an estimate after every revolution.
//!
//! The rows go through the same streaming session as the batch solve ([`Session`]), so the
//! final answer is the batch answer to the bit; a method that cannot run row by row is refused
//! by name before anything is read.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::Result;
use northfinder_core::units::{ARCMIN, DEG};
use northfinder_core::Solution;
use northfinder_solve::record::{Reader, RecentLines, RecordError};
use northfinder_solve::{Error, Method, Pairing, Session, Setup, SolveError, Solved, Warning};

use crate::emit;

/// How often a file that has stopped growing is looked at again.
const POLL: Duration = Duration::from_millis(100);

/// Reads `path` (`-` for standard input) line by line as it grows, feeds the session, and
/// prints each whole revolution's estimate (a line of text, or a JSON object a line). A file is
/// waited on until it has not grown for `idle`; standard input is read to its end.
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
        return Err(Error::solve(&name, |_| 0, SolveError::CannotStream { method }).into());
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
    let mut reader = Reader::new(source, &name);
    let mut session: Option<Session> = None;
    let mut lines = RecentLines::default();
    let fail = |lines: &RecentLines, e: SolveError| Error::solve(&name, |i| lines.line(i), e);
    let mut last_data = Instant::now();
    let mut ended = false;
    loop {
        let next = match reader.next_row()? {
            Some(row) => Some(row),
            None if ended => reader.finish()?,
            None if stdin || last_data.elapsed() >= idle => {
                ended = true;
                reader.finish()?
            }
            None => {
                if !stdin {
                    truncated(path, &name, reader.bytes())?;
                }
                std::thread::sleep(POLL);
                continue;
            }
        };
        let Some((line, row)) = next else {
            break;
        };
        last_data = Instant::now();
        let session = match &mut session {
            Some(s) => s,
            None => {
                let layout = reader.layout().expect("a row comes after the header");
                session.insert(
                    Session::new(setup, method, layout, pairing).map_err(|e| fail(&lines, e))?,
                )
            }
        };
        lines.push(line);
        let done = session.push_line(row, line).map_err(|e| fail(&lines, e))?;
        if let Some(revolution) = done {
            match session.estimate() {
                Ok(s) => emit(&progress(revolution, row.time, &s.solution, json))?,
                Err(e) => emit(&format!("revolution {revolution}: no estimate yet: {e}\n"))?,
            }
        }
    }
    let session = session.ok_or_else(|| reader.empty())?;
    let (layout, rows) = (session.layout(), session.rows());
    let assessed = session.finish().map_err(|e| fail(&lines, e))?;
    let mut solved = Solved::new(assessed, layout, rows);
    if let Some(line) = reader.unterminated() {
        solved.warnings.push(Warning::Unterminated { line });
    }
    Ok(solved)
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
