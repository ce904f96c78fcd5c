//! Output sets: every file of a command is written into a staging folder beside the target and
//! moved into place only when all of them are complete, so a failed or interrupted run leaves the
//! target exactly as it was (no half-old, half-new set, no stray temporary file). A SIGINT or
//! SIGTERM removes every staging folder before the process exits.

use crate::error::{Failure, EXIT_SIGINT, EXIT_SIGTERM};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Staging folders not yet committed; the signal handler removes them. Commit holds the lock
/// while it renames, so a signal never interrupts a set half-moved.
static STAGING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn io(path: &Path, what: &str, e: std::io::Error) -> Failure {
    Failure::Io(format!("{}: {what}: {e}", path.display()))
}

/// Remove every staging folder (called on a signal and before a quiet exit).
pub fn remove_all_staging() {
    let mut g = STAGING.lock().unwrap_or_else(|p| p.into_inner());
    for d in g.drain(..) {
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// Install the SIGINT/SIGTERM handler: clean up, then exit 130 or 143.
pub fn install_signal_handler() {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(sig) = signals.forever().next() {
            remove_all_staging();
            let _ = writeln!(std::io::stderr(), "\ninterrupted: no output written");
            std::process::exit(if sig == SIGINT {
                EXIT_SIGINT
            } else {
                EXIT_SIGTERM
            });
        }
    });
}

/// A set of output files on its way into a target folder.
pub struct OutputSet {
    target: PathBuf,
    staging: PathBuf,
    files: Vec<String>,
    done: bool,
}

impl OutputSet {
    /// Start a set for `target` (created on commit if missing). The staging folder is a hidden
    /// sibling of the target, or of its nearest existing ancestor, so the final rename stays on
    /// one file system and nothing new appears until commit.
    pub fn begin(target: &Path) -> Result<OutputSet, Failure> {
        if target.exists() && !target.is_dir() {
            return Err(Failure::Input(format!(
                "--out {}: exists and is not a directory",
                target.display()
            )));
        }
        let mut anchor = target.to_path_buf();
        while !anchor.exists() {
            match anchor.parent() {
                Some(p) if !p.as_os_str().is_empty() => anchor = p.to_path_buf(),
                _ => {
                    anchor = PathBuf::from(".");
                    break;
                }
            }
        }
        if !anchor.is_dir() {
            return Err(Failure::Input(format!(
                "--out {}: {} is not a directory",
                target.display(),
                anchor.display()
            )));
        }
        let base = if anchor == target {
            target
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .map(Path::to_path_buf)
                .unwrap_or_else(|| PathBuf::from("."))
        } else {
            anchor
        };
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_else(|| "out".into());
        let staging = base.join(format!(".{name}.airship-partial-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir_all(&staging).map_err(|e| {
            Failure::Io(format!(
                "--out {}: cannot write there (its staging folder {}: {e})",
                target.display(),
                staging.display()
            ))
        })?;
        STAGING
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .push(staging.clone());
        Ok(OutputSet {
            target: target.to_path_buf(),
            staging,
            files: Vec::new(),
            done: false,
        })
    }

    /// The target folder (for messages).
    pub fn target(&self) -> &Path {
        &self.target
    }

    fn staged(&mut self, name: &str) -> PathBuf {
        if !self.files.iter().any(|f| f == name) {
            self.files.push(name.to_string());
        }
        self.staging.join(name)
    }

    /// Write a whole file of the set.
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<(), Failure> {
        let p = self.staged(name);
        std::fs::write(&p, bytes).map_err(|e| io(&self.target.join(name), "cannot write", e))
    }

    /// A file of the set, streamed (buffered).
    pub fn create(&mut self, name: &str) -> Result<std::io::BufWriter<std::fs::File>, Failure> {
        let p = self.staged(name);
        let f = std::fs::File::create(&p)
            .map_err(|e| io(&self.target.join(name), "cannot write", e))?;
        Ok(std::io::BufWriter::with_capacity(1 << 16, f))
    }

    /// Move every file into the target folder; returns their final paths in the order written.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, Failure> {
        let mut g = STAGING.lock().unwrap_or_else(|p| p.into_inner());
        std::fs::create_dir_all(&self.target)
            .map_err(|e| io(&self.target, "cannot create output directory", e))?;
        // Every destination must be free or a file before anything moves, so a set is never
        // left half-moved.
        for f in &self.files {
            let dest = self.target.join(f);
            if dest.is_dir() {
                return Err(Failure::Io(format!(
                    "{}: cannot replace a directory with an output file; nothing written",
                    dest.display()
                )));
            }
        }
        let mut out = Vec::new();
        for f in &self.files {
            let dest = self.target.join(f);
            std::fs::rename(self.staging.join(f), &dest)
                .map_err(|e| io(&dest, "cannot move into place", e))?;
            out.push(dest);
        }
        let _ = std::fs::remove_dir_all(&self.staging);
        g.retain(|d| d != &self.staging);
        self.done = true;
        Ok(out)
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.staging);
            STAGING
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .retain(|d| d != &self.staging);
        }
    }
}

/// Finish a streamed file: flush it and report a failure as an I/O error.
pub fn finish(w: std::io::BufWriter<std::fs::File>, name: &str) -> Result<(), Failure> {
    w.into_inner()
        .map_err(|e| Failure::Io(format!("{name}: {}", e.error())))?
        .sync_all()
        .map_err(|e| Failure::Io(format!("{name}: {e}")))
}
