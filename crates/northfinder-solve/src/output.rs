//! Output files written whole or not at all.
//!
//! [`write_atomic`] writes into a temporary file beside the target (same folder, so the same
//! file system), flushes it to the disk, and renames it over the target: a reader sees the old
//! file or the new one, never a part; a crash or a failed write leaves the target as it was; two
//! writers of one path leave one whole file (the last to finish). A hand-written few lines
//! rather than a dependency: the solving crate stays small.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Writes the file at `path` atomically: `write` fills a buffered temporary file in the same
/// folder, which then replaces `path` (see the module docs). The temporary file is removed if
/// anything fails.
pub fn write_atomic<T>(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> io::Result<T>,
) -> io::Result<T> {
    let (temporary, file) = create_temporary(path)?;
    let result = (|| {
        let mut w = BufWriter::new(file);
        let value = write(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        fs::rename(&temporary, path)?;
        Ok(value)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&temporary);
    }
    result
}

/// A new temporary file beside `path`: `.NAME.PID.N.tmp`, created exclusively.
fn create_temporary(path: &Path) -> io::Result<(PathBuf, File)> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "no file name"))?
        .to_string_lossy()
        .into_owned();
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let temporary = dir.join(format!(".{name}.{}.{n}.tmp", std::process::id()));
        match OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary)
        {
            Ok(file) => return Ok((temporary, file)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn dir() -> PathBuf {
        let d = std::env::temp_dir().join(format!(
            "northfinder-output-test-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        fs::create_dir_all(&d).unwrap();
        d
    }

    /// A reader that opens the file while it is being replaced, many times over, sees the old
    /// text or the new one whole, never a part; a failed write leaves the old file and no
    /// temporary file behind.
    #[test]
    fn a_reader_never_sees_a_part() {
        let d = dir();
        let path = d.join("out.txt");
        let (a, b) = ("a".repeat(200_000), "b".repeat(300_000));
        write_atomic(&path, |w| w.write_all(a.as_bytes())).unwrap();
        let done = std::sync::atomic::AtomicBool::new(false);
        std::thread::scope(|s| {
            s.spawn(|| {
                for k in 0..200 {
                    let text = if k % 2 == 0 { &b } else { &a };
                    write_atomic(&path, |w| {
                        // Written in pieces, so that a plain write would be seen half done.
                        for chunk in text.as_bytes().chunks(4096) {
                            w.write_all(chunk)?;
                            w.flush()?;
                        }
                        Ok(())
                    })
                    .unwrap();
                }
                done.store(true, Ordering::Relaxed);
            });
            let mut seen = 0;
            while !done.load(Ordering::Relaxed) {
                let got = fs::read_to_string(&path).unwrap();
                assert!(got == a || got == b, "a part: {} bytes", got.len());
                seen += 1;
            }
            assert!(seen > 0);
        });
        let failed = write_atomic(&path, |w| {
            w.write_all(b"half")?;
            Err::<(), _>(io::Error::other("disk on fire"))
        });
        assert!(failed.is_err());
        let left = fs::read_to_string(&path).unwrap();
        assert!(left == a || left == b);
        let temporaries = fs::read_dir(&d)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .ends_with(".tmp")
            })
            .count();
        assert_eq!(temporaries, 0);
        fs::remove_dir_all(&d).unwrap();
    }
}
